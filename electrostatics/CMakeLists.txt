# electrostatics/: built-in modules written only against usr/ (electrostatics issue).
