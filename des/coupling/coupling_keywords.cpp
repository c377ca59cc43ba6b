#include "des/coupling/coupling_keywords.h"

#include <algorithm>
#include <optional>

#include "model/input/validation.h"

namespace tribofix::des::coupling {

namespace {

std::optional<InterpScheme> scheme_from_name(const std::string& name) {
  if (name == "NONE") return InterpScheme::None;
  if (name == "GARG_2012") return InterpScheme::Garg2012;
  if (name == "SQUARE_DPVM") return InterpScheme::SquareDpvm;
  return std::nullopt;
}

// Smallest cell width of the grid keywords, when they say enough (uniform: length / cells;
// DX(0..) when given).
std::optional<double> smallest_cell_width(const input::Deck& deck) {
  std::optional<double> smallest;
  const char* names[3][5] = {{"IMAX", "XLENGTH", "X_MIN", "X_MAX", "DX"},
                             {"JMAX", "YLENGTH", "Y_MIN", "Y_MAX", "DY"},
                             {"KMAX", "ZLENGTH", "Z_MIN", "Z_MAX", "DZ"}};
  for (const auto& n : names) {
    try {
      std::optional<double> w;
      if (deck.defined(n[4], 0)) {
        w = deck.real(n[4], 0);
      } else if (deck.defined(n[0])) {
        std::optional<double> length = deck.real_if_defined(n[1]);
        if (!length && deck.defined(n[2]) && deck.defined(n[3])) length = deck.real(n[3]) - deck.real(n[2]);
        if (length && deck.integer(n[0]) > 0) w = *length / static_cast<double>(deck.integer(n[0]));
      }
      if (w && *w > 0.0) smallest = smallest ? std::min(*smallest, *w) : *w;
    } catch (const input::DeckError&) {
      // A grid keyword this registry does not know: no grid check.
    }
  }
  return smallest;
}

}  // namespace

void validate_coupling(const input::Deck& deck, const std::string& file, input::Diagnostics& diagnostics) {
  const auto error = [&](const std::string& keyword, const std::string& message) {
    diagnostics.error(input::location_of(deck, keyword, file), keyword, message);
  };
  const auto warning = [&](const std::string& keyword, const std::string& message) {
    diagnostics.warning(input::location_of(deck, keyword, file), keyword, message);
  };
  const auto given = [&](const char* keyword) { return deck.find(keyword) != nullptr; };

  // ---- drag ----
  const std::string drag = deck.string("DRAG_TYPE");
  const std::optional<DragLaw> law = drag_law_from_name(drag);
  if (!law)
    error("DRAG_TYPE", "'" + drag + "' is an MFIX drag law TriboFIX does not implement for DEM; use 'SYAM_OBRIEN' "
                       "(MFIX default), 'GIDASPOW', 'GIDASPOW_BLEND', 'WEN_YU', 'BVK' or 'USER_DRAG'");
  if (law == DragLaw::UserDrag && !deck.logical("CALL_USR"))
    error("DRAG_TYPE", "'USER_DRAG' takes the drag law from the case plugin's tfx_usr_drag (MFIX usr_drag.f), but "
                       "CALL_USR is not .TRUE.: set CALL_USR = .T. and define tfx_usr_drag in a usr_*.cpp / usr_*.f90 "
                       "of the case folder (usr/tribofix_usr.h), or choose a built-in DRAG_TYPE");
  for (const char* c : {"DRAG_C1", "DRAG_D1"})
    if (given(c) && law && *law != DragLaw::SyamOBrien)
      warning(c, std::string("has no effect with DRAG_TYPE = '") + drag + "' (it calibrates SYAM_OBRIEN only)");

  // ---- interpolation (MFIX check_solids_common_discrete.f) ----
  const std::string scheme_name = deck.string("DES_INTERP_SCHEME");
  const std::optional<InterpScheme> scheme = scheme_from_name(scheme_name);
  const bool width_given = deck.defined("DES_INTERP_WIDTH");
  if (!scheme) {
    error("DES_INTERP_SCHEME", "'" + scheme_name + "' is not implemented" +
                                   (scheme_name == "LINEAR_HAT" ? " (MFIX uses it for MP-PIC only)" : "") +
                                   "; use 'NONE', 'GARG_2012' or 'SQUARE_DPVM'");
  } else if (*scheme == InterpScheme::None) {
    for (const char* k : {"DES_INTERP_ON", "DES_INTERP_MEAN_FIELDS"})
      if (deck.logical(k))
        error(k, "needs an interpolation scheme but DES_INTERP_SCHEME = 'NONE' (MFIX Error 2001); set "
                 "DES_INTERP_SCHEME = 'GARG_2012' or 'SQUARE_DPVM' (with DES_INTERP_WIDTH)");
    if (width_given)
      error("DES_INTERP_WIDTH", "DES_INTERP_SCHEME = 'NONE' has no adjustable width (MFIX Error 2100); remove "
                                "DES_INTERP_WIDTH or use DES_INTERP_SCHEME = 'SQUARE_DPVM'");
  } else if (*scheme == InterpScheme::Garg2012) {
    if (width_given)
      error("DES_INTERP_WIDTH", "DES_INTERP_SCHEME = 'GARG_2012' has no adjustable width (MFIX Error 2100); "
                                "remove DES_INTERP_WIDTH or use DES_INTERP_SCHEME = 'SQUARE_DPVM'");
  } else if (*scheme == InterpScheme::SquareDpvm) {
    if (!width_given) {
      error("DES_INTERP_SCHEME", "'SQUARE_DPVM' needs DES_INTERP_WIDTH, the filter width in m (MFIX Error 2120), "
                                 "e.g. 1.5 particle diameters and at most twice the smallest cell width");
    } else if (const std::optional<double> dmin = smallest_cell_width(deck)) {
      const double w = deck.real("DES_INTERP_WIDTH");
      if (0.5 * w > *dmin)
        error("DES_INTERP_WIDTH", input::message_number(w) + " m is too large: half the width must not exceed the "
                                  "smallest cell width " + input::message_number(*dmin) +
                                  " m (MFIX Error 2130); expected at most " + input::message_number(2.0 * *dmin));
    }
    if (!deck.logical("DES_INTERP_ON") && !deck.logical("DES_INTERP_MEAN_FIELDS"))
      warning("DES_INTERP_SCHEME", "'SQUARE_DPVM' is used only with DES_INTERP_ON = .TRUE. (gas values at the "
                                   "particles, drag deposition) or DES_INTERP_MEAN_FIELDS = .TRUE. (solids volume "
                                   "fraction); neither is set, so every transfer uses the particle's own cell");
  }

  // ---- volume fraction ----
  if (deck.defined("DES_EPG_CLIP") && deck.real("DES_EPG_CLIP") >= 1.0)
    error("DES_EPG_CLIP", "a gas volume fraction floor of " + input::message_number(deck.real("DES_EPG_CLIP")) +
                          " leaves no room for particles; expected a value below 1, e.g. 0.35");

  // ---- nothing to couple to ----
  if (deck.defined("RO_G0") && deck.real("RO_G0") == 0.0)
    for (const char* k : {"DRAG_TYPE", "DRAG_C1", "DRAG_D1", "DES_INTERP_ON", "DES_INTERP_MEAN_FIELDS",
                          "DES_INTERP_SCHEME", "DES_INTERP_WIDTH", "DES_ONEWAY_COUPLED", "DES_EXPLICITLY_COUPLED",
                          "DES_EPG_CLIP"})
      if (given(k)) warning(k, "has no effect in a pure granular run (RO_G0 = 0.0: no gas phase)");
}

CouplingSettings coupling_settings_from_deck(const input::Deck& deck) {
  CouplingSettings s;
  s.drag.law = drag_law_from_name(deck.string("DRAG_TYPE")).value_or(DragLaw::SyamOBrien);
  s.drag.c1 = deck.real("DRAG_C1");
  s.drag.d1 = deck.real("DRAG_D1");
  s.interpolation.scheme = scheme_from_name(deck.string("DES_INTERP_SCHEME")).value_or(InterpScheme::None);
  s.interpolation.interp_on = deck.logical("DES_INTERP_ON");
  // GARG_2012 forces DES_INTERP_MEAN_FIELDS (check_solids_common_discrete.f).
  s.interpolation.interp_mean_fields =
      deck.logical("DES_INTERP_MEAN_FIELDS") || s.interpolation.scheme == InterpScheme::Garg2012;
  s.interpolation.width = deck.real_if_defined("DES_INTERP_WIDTH").value_or(0.0);
  s.oneway = deck.logical("DES_ONEWAY_COUPLED");
  s.explicitly_coupled = deck.logical("DES_EXPLICITLY_COUPLED");
  s.epg_clip = deck.real_if_defined("DES_EPG_CLIP");
  return s;
}

}  // namespace tribofix::des::coupling
