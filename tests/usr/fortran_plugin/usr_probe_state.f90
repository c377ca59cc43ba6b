! Test plugin state, in its own file on purpose: usr_probe.f90 USEs this module and sorts before
! it by name, so the test also checks that the plugin builder compiles modules first.
module probe_state
  implicit none
  integer, save :: usr1_calls = 0
end module probe_state
