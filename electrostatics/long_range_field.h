// The long-range field of the DIPOLE_LR model (seed eqs. 9-11): the particles' and walls' charge
// summed per grid cell (eq. 9), the field at each reference cell as the sum over the other cells
// within a cut-off (eq. 10, in vector form: K Q_c (X_rc - X_c)/|X_rc - X_c|^3), and the force
// q E of the particle's cell on each particle (eq. 11; the seed prints a minus sign with the
// field of the surrounding cells, the physical force on q in field E is +q E).
//
// Placement: as published, a cell's charge sits at the cell centre; optionally at its charge
// centroid (physics.md §6: removes the cell-dipole error of the monopole expansion). The
// reference point is the cell centre in both. The cell's own charge is left out (d = 0).
//
// Pure numerics (no usr API): the DIPOLE_LR module fills it and reads it; tests use it directly.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace tribofix::electrostatics {

class CellField {
 public:
  struct Grid {
    std::array<double, 3> lo{0.0, 0.0, 0.0};
    std::array<double, 3> hi{1.0, 1.0, 1.0};
    std::array<int, 3> cells{1, 1, 1};
  };
  // cutoff: cells whose centres are farther apart are left out, m (infinite = all).
  // cloud_in_cell: charges are shared among the 8 cells whose centres surround them (trilinear
  // weights) instead of going to their own cell, and field_at(.., true) reads the field back with
  // the same weights (the P3M assignment: the far field is continuous in a particle's position,
  // and a particle's own charge exerts no force on it because the kernel is odd).
  void configure(const Grid& grid, double cutoff, bool centroid, bool cloud_in_cell = false);

  std::size_t cell_count() const { return charge_.size(); }
  // The cell of a point (points outside the box go to the nearest cell).
  std::size_t cell_of(const double x[3]) const;
  std::array<double, 3> cell_centre(std::size_t cell) const;

  void clear();
  void add_charge(const double x[3], double q);   // seed eq. 9 (or cloud in cell)
  // The 8 cells around x (cell-centre trilinear weights, constant beyond the outermost centres).
  void trilinear(const double x[3], std::size_t cells[8], double weights[8]) const;
  // Fields at every cell that holds a charge source or is marked as a target (mark_target).
  void mark_target(std::size_t cell) { target_[cell] = 1; }
  void compute();                                  // seed eq. 10
  const double* field(std::size_t cell) const { return &field_[3 * cell]; }  // V/m, E at the cell centre
  // The field at a point: its cell's value (as published), or interpolated trilinearly between
  // the cell centres around it (constant beyond the outermost centres). Interpolation needs the
  // fields of every cell: mark_all_targets() before compute().
  void field_at(const double x[3], bool interpolate, double out[3]) const;
  void mark_all_targets() { std::fill(target_.begin(), target_.end(), std::uint8_t{1}); }
  // What one unit of charge in `source` contributes to the field at `target`'s centre, as
  // compute() counted it (zero for the same cell or beyond the cut-off).
  void unit_field(std::size_t target, std::size_t source, double out[3]) const;
  // Where cell c's charge is placed (centre or centroid) and how much it is.
  std::array<double, 3> source_position(std::size_t cell) const;
  double charge(std::size_t cell) const { return charge_[cell]; }
  double cutoff() const { return cutoff_; }
  // The cell charges and fields of the last compute(), for a restart to continue from (the
  // fields are applied between refreshes). restore() is false when the size does not fit.
  void append_state(std::vector<double>& out) const;
  bool restore_state(std::span<const double> state);
  long sources_last() const { return sources_last_; }
  // Several ranks: the sources added since clear() (cell charges, moments, |q|, target marks) as
  // one array, summed over the ranks by the caller and put back before compute(), so that every
  // rank computes the field of all particles (docs/parallel.md "Electrostatics on N ranks").
  std::vector<double> sources() const;
  void set_sources(std::span<const double> summed);

 private:
  Grid grid_;
  std::array<double, 3> width_{};
  double cutoff_ = 0.0;
  bool centroid_ = false;
  bool cloud_in_cell_ = false;
  std::vector<double> charge_;       // C per cell
  std::vector<double> moment_;       // sum q x (3 per cell), for the centroid
  std::vector<double> abs_charge_;   // sum |q| per cell
  std::vector<std::uint8_t> target_;
  std::vector<double> field_;        // 3 per cell
  // Centre placement: the field of a unit charge at cell offset (di, dj, dk), 3 per offset.
  std::vector<double> kernel_;
  std::array<int, 3> kernel_half_{};
  bool use_kernel_ = false;
  long sources_last_ = 0;
};

}  // namespace tribofix::electrostatics
