// The reasons shown when an accepted MFIX keyword has no effect here, shared by the keyword
// tables of several categories (each table keeps its own category names).
#pragma once

namespace tribofix::input::notes {

inline constexpr const char* kCgpOnly = "coarse-grained DEM only: SOLIDS_MODEL = 'CGP' is not supported, so this parameter has no effect";
inline constexpr const char* kCutCellParam = "cut-cell geometry parameter: no cut cells in TriboFIX, so it has no effect";
inline constexpr const char* kGspOnly = "glued-sphere DEM only: SOLIDS_MODEL = 'GSP' is not supported, so this parameter has no effect";
inline constexpr const char* kIsothermal = "isothermal: the energy equation is not solved and temperatures have no effect";
inline constexpr const char* kLaminar = "laminar gas: no turbulence model is applied (only TURBULENCE_MODEL = 'NONE' is meaningful)";
inline constexpr const char* kNoChemistry = "no chemistry: reactions are not computed";
inline constexpr const char* kNoScalars = "no user-defined scalar transport equations are solved";
inline constexpr const char* kNoSpecies = "no species: gas and particles are single-component, species equations are not solved";
inline constexpr const char* kNoStl = "no STL geometry: walls are the box faces and the wall cells of the grid";
inline constexpr const char* kPicOnly = "MP-PIC only: SOLIDS_MODEL = 'PIC' is not supported, so this parameter has no effect";
inline constexpr const char* kSqpOnly = "superquadric DEM only: SOLIDS_MODEL = 'SQP' is not supported, so this parameter has no effect";
inline constexpr const char* kTfmOnly = "two-fluid (TFM) model only: TriboFIX has no continuum solids phase, solids are DEM particles";

}  // namespace tribofix::input::notes
