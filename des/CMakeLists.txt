# des/: discrete elements (DEM issue). Sources are added to tribofix_core here.
