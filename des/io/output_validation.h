// Input rules of the DEM output keywords (VTK particle regions, PRINT_DES_DATA, SPX_DT), run
// with the other validators before any work.
#pragma once

#include <string>

#include "model/input/deck.h"
#include "model/input/diagnostics.h"

namespace tribofix::des::io {

// Matches input::Validator. Errors: WRITE_VTK_FILES = .T. without a VTK_DATA = 'P' region; a
// region of another VTK_DATA kind (cells, STL, force chains: not implemented); a particle region
// without VTK_DT or VTK_FILEBASE, with an unusable or duplicate VTK_FILEBASE, with a west face
// east of its east face (etc.), with VTK_T_START after VTK_T_END, or asking for
// VTK_PART_USR_VAR(l,i) beyond DES_USR_VAR_SIZE; PRINT_DES_DATA = .T. with DES_OUTPUT_TYPE =
// 'TECPLOT' or without SPX_DT(1). Warnings: VTK regions given while WRITE_VTK_FILES = .F.;
// SPX_DT(n) that sets nothing (no SPx files are written).
void validate_particle_output(const input::Deck& deck, const std::string& input_file,
                              input::Diagnostics& diagnostics);

}  // namespace tribofix::des::io
