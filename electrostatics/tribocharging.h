// Condenser-model tribocharging (seed eqs. 5-6) on the DEM's contact events: a module written
// only against the usr API, selected by DES_TRIBOCHARGING = .T.
//
// Sign convention: seed eq. 5's Delta q is the charge that particle i GIVES to j (q_i -= dq,
// q_j += dq); with that reading the "+ xi z" term makes the update stable (d(dq)/dq_i > 0, so the
// charge difference relaxes), and a particle of higher work function than its partner ends
// negative (it takes electrons), as the condenser picture says. Eq. 6 likewise: the wall gains dq.
//
// Per contact and transfer area dS (the increase of the Hertz area pi R* delta_max in INCREMENTAL
// mode; the whole S_m at the contact's end in IMPACT mode) with k = eta eps0 / z and acceleration a:
//   dq = a k dS [ dPhi/e + xi z K (q_i/r_i^2 - q_j/r_j^2) ]          (seed eq. 5; eq. 6 with q_j = 0)
// evaluated implicitly (charges after the transfer on the right-hand side), which solves to
//   dq = a k dS [ dPhi/e + xi z K (q_i/r_i^2 - q_j/r_j^2) ] / (1 + a k dS xi z K (1/r_i^2 + 1/r_j^2))
// for any dS: unconditionally stable, it never overshoots the equilibrium, and q_i + q_j is kept to
// round-off. The wall's saturation charge q_inf = -4 pi eps0 r^2 dPhi/(e xi z) is independent of k,
// dS (impact speed, modulus) and a.
#pragma once

#include "usr/tribofix_module.h"

namespace tribofix::electrostatics {

const usr::ModuleEntry& tribocharging_module_entry();

// The implicit transfer (C) from i to j for one area increment (m^2): exposed for tests.
struct ChargingPair {
  double coefficient = 0.0;     // a k = a eta eps0 / z, F/m^2
  double xi_z_k = 0.0;          // xi z K = xi z / (4 pi eps0), V m^2 / C
  double potential = 0.0;       // (Phi_i - Phi_j)/e, V
};
double condenser_transfer(const ChargingPair& pair, double area, double q_i, double r_i, double q_j, double r_j,
                          bool wall);

}  // namespace tribofix::electrostatics
