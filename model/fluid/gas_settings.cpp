#include "model/fluid/gas_settings.h"

#include "model/input/validation.h"

namespace tribofix::fluid {

bool limiter_from_discretize(long number, Limiter& limiter) {
  switch (number) {
    case 0:
    case 1: limiter = Limiter::Upwind; return true;  // 1: FOUP written with down-wind factors
    case 2: limiter = Limiter::Superbee; return true;
    case 6: limiter = Limiter::Muscl; return true;
    case 7: limiter = Limiter::VanLeer; return true;
    case 8: limiter = Limiter::Minmod; return true;
    default: return false;
  }
}

const char* limiter_name(Limiter limiter) {
  switch (limiter) {
    case Limiter::Upwind: return "FOUP";
    case Limiter::Superbee: return "Superbee";
    case Limiter::Muscl: return "MUSCL";
    case Limiter::VanLeer: return "van Leer";
    case Limiter::Minmod: return "minmod";
  }
  return "?";
}

bool gas_requested(const input::Deck& deck) {
  if (deck.defined("RO_G0")) return deck.real("RO_G0") != 0.0;
  return deck.defined("MW_AVG");
}

GasSettings gas_settings_from_deck(const input::Deck& deck, const std::string& input_file,
                                   input::Diagnostics& diagnostics) {
  GasSettings s;
  const auto where = [&](const char* name, input::Index index = {}) {
    return input::location_of(deck, name, input_file, index);
  };
  const auto error = [&](const char* name, input::Index index, const std::string& message) {
    diagnostics.error(where(name, index), name, message);
  };

  // ---- properties ----
  if (deck.defined("RO_G0")) {
    s.density = deck.real("RO_G0");
    if (s.density < 0.0) error("RO_G0", {}, "a negative gas density; expected RO_G0 > 0 (or 0.0 for no gas)");
  } else if (deck.defined("MW_AVG")) {
    s.ideal_gas = true;
    s.molecular_weight = deck.real("MW_AVG");
  }
  s.reference_pressure = deck.real("P_REF");
  if (deck.defined("MU_G0")) s.viscosity = deck.real("MU_G0");
  else
    error("MU_G0", {}, "the gas viscosity is undefined: MFIX would then use Sutherland's law, which is not "
                       "implemented; expected a constant MU_G0 (e.g. 1.8E-5 Pa.s for air)");
  s.gravity = {deck.real_if_defined("GRAVITY_X").value_or(0.0),
               deck.real_if_defined("GRAVITY_Y").value_or(-deck.real("GRAVITY")),
               deck.real_if_defined("GRAVITY_Z").value_or(0.0)};
  if (!deck.defined("DT"))
    error("DT", {}, "DT is undefined, which in MFIX means a steady-state gas solve; it is not implemented: "
                    "expected a time step DT (s), e.g. DT = 1.0E-4");

  // ---- outer iterations ----
  s.max_iterations = static_cast<int>(deck.integer("MAX_NIT"));
  s.tolerance = deck.real("TOL_RESID");
  s.divergence = deck.real("TOL_DIVERGE");
  s.relax_pressure = deck.real("UR_FAC", 1);
  for (int a = 0; a < 3; ++a) s.relax_velocity[static_cast<std::size_t>(a)] = deck.real("UR_FAC", 3 + a);
  for (int e : {1, 3, 4, 5}) {
    const double ur = deck.real("UR_FAC", e);
    if (!(ur > 0.0 && ur <= 1.0))
      error("UR_FAC", e, "under-relaxation factor " + input::message_number(ur) + " of equation " +
                             std::to_string(e) + "; expected 0 < UR_FAC <= 1");
  }
  for (int e : {3, 4, 5}) {
    Limiter limiter = Limiter::Upwind;
    const long number = deck.integer("DISCRETIZE", e);
    if (!limiter_from_discretize(number, limiter))
      error("DISCRETIZE", e, "scheme " + std::to_string(number) +
                                 " is not implemented for the gas momentum; expected 0 or 1 (FOUP), 2 (Superbee), "
                                 "6 (MUSCL), 7 (van Leer) or 8 (minmod)");
    s.convection[static_cast<std::size_t>(e - 3)] = limiter;
  }
  if (deck.integer("DISCRETIZE", 1) != 0 && deck.find("DISCRETIZE", 1))
    diagnostics.warning(where("DISCRETIZE", 1), "DISCRETIZE",
                        "DISCRETIZE(1) (the pressure correction) has no convection term; the value is not used");

  // ---- linear solvers ----
  const auto linear = [&](int e, bool pressure) {
    LinearSettings l;
    const long method = deck.integer("LEQ_METHOD", e);
    // The pressure correction matrix is symmetric positive definite: CG unless the deck asks.
    const bool explicit_method = deck.find("LEQ_METHOD", e) != nullptr;
    if (pressure && !explicit_method) l.method = LinearMethod::CG;
    else if (method == 2) l.method = LinearMethod::BiCGStab;
    else if (method == 3) l.method = LinearMethod::GMRES;
    else if (method == 5) {
      if (!pressure)
        error("LEQ_METHOD", e, "CG (5) needs a symmetric matrix, and the momentum equation " + std::to_string(e) +
                                   " is not symmetric (convection); expected 2 (BiCGSTAB) or 3 (GMRES)");
      l.method = LinearMethod::CG;
    } else
      error("LEQ_METHOD", e, "linear solver " + std::to_string(method) +
                                 " is not implemented; expected 2 (BiCGSTAB), 3 (GMRES) or 5 (CG, pressure only)");
    l.max_iterations = static_cast<int>(deck.integer("LEQ_IT", e));
    l.tolerance = deck.real("LEQ_TOL", e);
    const std::string pc = deck.string("LEQ_PC", e);
    l.preconditioner = pc == "NONE" ? Preconditioner::None : (pc == "DIAG" ? Preconditioner::Diagonal : Preconditioner::Line);
    return l;
  };
  s.pressure = linear(1, true);
  for (int e : {3, 4, 5}) s.momentum[static_cast<std::size_t>(e - 3)] = linear(e, false);

  // ---- time step ----
  s.dt_min = deck.real("DT_MIN");
  s.dt_max = deck.real("DT_MAX");
  s.dt_factor = deck.real("DT_FAC");
  if (!(s.dt_factor > 0.0 && s.dt_factor <= 1.0))
    error("DT_FAC", {}, "DT_FAC = " + input::message_number(s.dt_factor) +
                            "; expected 0 < DT_FAC <= 1 (1 keeps DT constant, MFIX's default is 0.9)");
  if (deck.defined("DT") && deck.real("DT") < s.dt_min)
    error("DT", {}, "DT = " + input::message_number(deck.real("DT")) + " is below DT_MIN = " +
                        input::message_number(s.dt_min) + "; expected DT_MIN <= DT <= DT_MAX");
  if (!(s.dt_max >= s.dt_min))
    error("DT_MAX", {}, "DT_MAX = " + input::message_number(s.dt_max) + " is below DT_MIN = " +
                            input::message_number(s.dt_min) + "; expected DT_MIN <= DT_MAX");
  return s;
}

}  // namespace tribofix::fluid
