// The far field of DIPOLE_POISSON (beyond the seed; physics.md §6, the P3M idea): each charge is
// split into a Gaussian cloud of width sigma, whose field the mesh carries, and the rest, which
// acts only at short range. The clouds are deposited on a fine grid, the potential solves
//   eps0 lap(phi) = -rho                                                     (Poisson)
// with SUNDIALS PCG (7-point Laplacian, Jacobi preconditioner, warm start), and E = -grad(phi) is
// read back at each particle as the average over its own cloud (the same weights: no self-force). Walls: grounded
// conductors (phi = 0 on the box faces) or open (phi on the faces = the free-space potential of
// all the charges, summed directly or over blocks of nodes). The pair force that the mesh gives two
// clouds in free space, K q_i q_j [erf(r/2s)/r^2 - exp(-r^2/4s^2)/(s sqrt(pi) r)], is what the
// short range must subtract from its own pair force (cloud_pair_force) so nothing is counted twice.
#pragma once

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace tribofix::electrostatics {

// The force between two Gaussian clouds of width sigma (each), charges q_i, q_j, centre distance
// r, in free space; positive = repulsion. Tends to Coulomb for r >> sigma, to 0 as r -> 0.
double cloud_pair_force(double q_i, double q_j, double r, double sigma);

class PoissonField {
 public:
  enum class Boundary { Grounded, Open };
  struct Grid {
    std::array<double, 3> lo{0.0, 0.0, 0.0};
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    std::array<int, 3> nodes{8, 8, 8};  // cell-centred nodes along x, y, z
  };
  PoissonField();
  ~PoissonField();
  PoissonField(const PoissonField&) = delete;
  PoissonField& operator=(const PoissonField&) = delete;

  // sigma: the clouds' width (m); tolerance: PCG relative residual.
  void configure(const Grid& grid, double sigma, Boundary boundary, double tolerance = 1e-8);
  void clear();
  void add_charge(const double x[3], double q);  // a Gaussian cloud, its node weights summing to 1
  // Solves for phi and the node fields; false when PCG did not converge (the field is still the
  // last iterate). iterations() tells how many it took.
  bool solve();
  void field_at(const double x[3], double out[3]) const;  // V/m at a point, trilinear
  // The field averaged over a cloud at x with the weights of add_charge (what the particle's
  // cloud feels): with the same weights for spreading and gathering, a cloud exerts no force on
  // itself (the discrete operator is symmetric, the gradient odd), and two clouds interact as
  // cloud_pair_force up to the mesh's discretisation error.
  void cloud_field(const double x[3], double out[3]) const;
  double potential_at_node(std::size_t node) const { return phi_[node]; }
  int iterations() const { return iterations_; }
  std::size_t node_count() const { return phi_.size(); }
  double sigma() const { return sigma_; }
  // For the restart: potential and node fields of the last solve.
  void append_state(std::vector<double>& out) const;
  bool restore_state(const double* data, std::size_t size);

  // The operator and preconditioner the PCG callbacks apply: -lap with homogeneous Dirichlet
  // faces, and its inverse diagonal (Jacobi).
  void apply_laplacian(const double* in, double* out) const;
  void apply_preconditioner(const double* in, double* out) const;

 private:
  struct Solver;  // the SUNDIALS objects (RAII), in the .cpp
  void boundary_values();
  void cloud(const double x[3], int first[3], int last[3]) const;  // nodes and weights_ of a cloud
  std::size_t node(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(grid_.nodes[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(grid_.nodes[0]) +
           static_cast<std::size_t>(i);
  }

  Grid grid_;
  std::array<double, 3> h_{};
  double sigma_ = 0.0, tolerance_ = 1e-8;
  Boundary boundary_ = Boundary::Open;
  std::vector<double> rho_;         // C/m^3 at the nodes
  std::vector<double> phi_;         // V
  std::vector<double> field_;       // V/m, 3 per node
  std::vector<double> face_phi_[6]; // boundary potentials on the faces x-, x+, y-, y+, z-, z+
  std::vector<double> sources_;     // x, y, z, q of every charge added since clear()
  mutable std::vector<double> weights_;  // scratch of cloud()
  int iterations_ = 0;
  std::unique_ptr<Solver> solver_;
};

}  // namespace tribofix::electrostatics
