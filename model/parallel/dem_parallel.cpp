#include "model/parallel/dem_parallel.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include "model/input/diagnostics.h"
#include "model/parallel/decomposition_settings.h"
#include "model/parallel/load_balance.h"
#include "model/parallel/metis_partition.h"
#include "model/parallel/mpi_util.h"
#include "model/parallel/partition_weights.h"
#include "usr/tribofix_usr.h"

namespace tribofix::parallel {
namespace {

constexpr std::size_t kEntryWidth = 7;  // lo id, hi id, spring x3, state x2 (ids < 2^32: exact in a double)

std::uint64_t pair_key(std::int64_t a, std::int64_t b) {
  const auto ua = static_cast<std::uint64_t>(std::min(a, b));
  const auto ub = static_cast<std::uint64_t>(std::max(a, b));
  return (ua << 32) | ub;
}

// The listed pair of rows i and j (rows [0, owned) this rank's own, the rest ghosts) is this
// rank's to count or write: both own, or one own and the rule gives the pair to its rank. Of the
// ranks that list a pair, exactly one says yes.
bool counts_here(std::size_t i, std::size_t j, std::size_t owned, const std::int64_t* id) {
  if (i < owned && j < owned) return true;
  if (i < owned) return tfx_computes_cross_pair(id[i], id[j]) != 0;
  if (j < owned) return tfx_computes_cross_pair(id[j], id[i]) != 0;
  return false;
}

// Collective: buffers[r] goes to rank r; the received values in source-rank order.
std::vector<double> alltoallv(MPI_Comm comm, const std::vector<std::vector<double>>& buffers) {
  const int size = comm_size(comm);
  std::vector<int> send_counts(static_cast<std::size_t>(size)), recv_counts(static_cast<std::size_t>(size));
  std::vector<int> send_offsets(static_cast<std::size_t>(size)), recv_offsets(static_cast<std::size_t>(size));
  std::vector<double> send;
  for (int r = 0; r < size; ++r) {
    send_offsets[static_cast<std::size_t>(r)] = static_cast<int>(send.size());
    send_counts[static_cast<std::size_t>(r)] = static_cast<int>(buffers[static_cast<std::size_t>(r)].size());
    send.insert(send.end(), buffers[static_cast<std::size_t>(r)].begin(), buffers[static_cast<std::size_t>(r)].end());
  }
  mpi_check(MPI_Alltoall(send_counts.data(), 1, MPI_INT, recv_counts.data(), 1, MPI_INT, comm), "MPI_Alltoall");
  int total = 0;
  for (int r = 0; r < size; ++r) {
    recv_offsets[static_cast<std::size_t>(r)] = total;
    total += recv_counts[static_cast<std::size_t>(r)];
  }
  std::vector<double> recv(static_cast<std::size_t>(total));
  mpi_check(MPI_Alltoallv(send.data(), send_counts.data(), send_offsets.data(), MPI_DOUBLE, recv.data(),
                          recv_counts.data(), recv_offsets.data(), MPI_DOUBLE, comm),
            "MPI_Alltoallv");
  return recv;
}

std::vector<PairHistory> unpack(const std::vector<double>& values) {
  std::vector<PairHistory> out(values.size() / kEntryWidth);
  for (std::size_t e = 0; e < out.size(); ++e) {
    const double* v = values.data() + e * kEntryWidth;
    out[e].lo = static_cast<std::int64_t>(v[0]);
    out[e].hi = static_cast<std::int64_t>(v[1]);
    std::copy(v + 2, v + kEntryWidth, out[e].values.begin());
  }
  return out;
}

void pack(const PairHistory& h, std::vector<double>& out) {
  out.push_back(static_cast<double>(h.lo));
  out.push_back(static_cast<double>(h.hi));
  out.insert(out.end(), h.values.begin(), h.values.end());
}

// METIS weights: one constraint, each cell's particle work (partition_weights.h: 100 per
// particle and its contacts' share) + 1, so the empty cells still count a little (a map of a box
// without particles is then an even cell split).
std::vector<std::int64_t> cell_weights(std::vector<std::int64_t> work_per_cell) {
  for (std::int64_t& w : work_per_cell) w += 1;
  return work_per_cell;
}

double largest_radius(MPI_Comm comm, const des::ParticleStore& store) {
  const double* r = store.real(des::Real::Radius);
  double local = 0.0;
  for (std::size_t i = 0; i < store.size(); ++i) local = std::max(local, r[i]);
  double global = 0.0;
  mpi_check(MPI_Allreduce(&local, &global, 1, MPI_DOUBLE, MPI_MAX, comm), "MPI_Allreduce");
  return global;
}

}  // namespace

DemParallel::DemParallel(MPI_Comm comm, const input::Deck& deck, const std::string& input_file,
                         const des::DemSolver& solver) {
  mpi_check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");
  rank_ = comm_rank(comm_);
  size_ = comm_size(comm_);
  const double r_max = largest_radius(comm_, solver.particles());
  skin_ = solver.settings().skin;
  cutoff_ = 2.0 * r_max + skin_;
  distance_ = cutoff_;

  const des::Domain& domain = solver.domain();
  geometry::Box box;
  box.lo = domain.lo;
  box.hi = domain.hi;
  const bool two_d = deck.logical("NO_K");
  std::array<int, 3> cells{1, 1, 1};
  if (deck.defined("IMAX") && deck.defined("JMAX")) {
    cells[0] = static_cast<int>(deck.integer("IMAX"));
    cells[1] = static_cast<int>(deck.integer("JMAX"));
    cells[2] = two_d || !deck.defined("KMAX") ? 1 : static_cast<int>(deck.integer("KMAX"));
  } else {
    // No fluid grid: cells of 4 diameters, fine enough to cut a bed into slabs or METIS parts,
    // coarse enough that the owner map and the ghost test stay cheap.
    const double width = 8.0 * r_max;
    for (std::size_t a = 0; a < 3; ++a) {
      if (a == 2 && two_d) break;
      const double n = std::floor((box.hi[a] - box.lo[a]) / width);
      cells[a] = static_cast<int>(std::clamp(n, 1.0, 4096.0));
    }
  }
  grid_ = grid::CartesianGrid(box, cells, two_d);

  input::Diagnostics diagnostics;
  const std::optional<DecompositionSettings> settings = read_decomposition(deck, size_, cells, diagnostics);
  if (!settings) {
    std::string text;
    for (const input::Diagnostic& d : diagnostics.all()) text += (text.empty() ? "" : "\n") + d.format();
    throw std::runtime_error(text.empty() ? input_file + ": the domain decomposition is invalid" : text);
  }
  if (settings->method == DecompositionMethod::Metis) {
    // Every rank holds every particle here: its own sums are the global ones. The contacts are
    // those of the positions (a restart's settled bed; a seeded lattice has none).
    contact_weight_ = settings->contact_weight;
    const des::ParticleStore& p = solver.particles();
    const std::vector<std::int64_t> work =
        particle_work(contact_weight_ > 0.0 ? touching_half_contacts(p, p.size(), domain)
                                            : std::vector<std::int64_t>(p.size(), 0),
                      contact_weight_);
    std::vector<std::int64_t> per_cell(grid_.cell_count(), 0);
    const double *x = p.real(des::Real::X), *y = p.real(des::Real::Y), *z = p.real(des::Real::Z);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const grid::CellIndex c = grid_.cell_of({x[i], y[i], z[i]});
      per_cell[grid_.cell(c.i, c.j, c.k)] += work[i];
    }
    map_ = metis_map(comm_, cells, cell_weights(std::move(per_cell)), {});
    char weights[120];
    std::snprintf(weights, sizeof weights, "METIS (particle weights, a contact %.3g particles)", contact_weight_);
    method_ = weights;
    rebalance_interval_ = settings->rebalance_interval;
    imbalance_threshold_ = settings->imbalance_threshold;
    if (rebalance_interval_) {
      char text[120];
      std::snprintf(text, sizeof text, "; re-balanced every DLB_DT = %.4E s above DLB_IMBALANCE = %.3g",
                    *rebalance_interval_, imbalance_threshold_);
      method_ += text;
    }
  } else {
    map_ = OwnershipMap::cartesian(cells, settings->nodes);
    method_ = "NODESI x NODESJ x NODESK = " + std::to_string(settings->nodes[0]) + " x " +
              std::to_string(settings->nodes[1]) + " x " + std::to_string(settings->nodes[2]);
  }
  for (des::Real c : {des::Real::X, des::Real::Y, des::Real::Z, des::Real::VX, des::Real::VY, des::Real::VZ,
                      des::Real::WX, des::Real::WY, des::Real::WZ})
    refresh_columns_.reals.push_back(static_cast<std::size_t>(c));
  pairs_once_ = deck.string("DES_CROSS_RANK_PAIRS") != "TWICE";
}

DemParallel::~DemParallel() {
  if (comm_ != MPI_COMM_NULL) {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Comm_free(&comm_);
  }
}

std::string DemParallel::describe() const {
  const std::array<int, 3> c = map_.cells();
  char line[300];
  std::snprintf(line, sizeof line,
                "parallel DEM: %d ranks, %s on %d x %d x %d ownership cells, ghosts within %.4E m (2 r_max + skin)",
                size_, method_.c_str(), c[0], c[1], c[2], distance_);
  return line;
}

void DemParallel::start(des::DemSolver& solver) {
  des::ParticleStore& store = solver.particles();
  // Every rank holds every particle here: the history of the full list covers every pair.
  const std::vector<PairHistory> history = local_history(solver, false);
  const std::vector<int> owners = particle_owners(map_, grid_, store, store.size());
  std::vector<std::uint8_t> foreign(store.size());
  for (std::size_t i = 0; i < store.size(); ++i) foreign[i] = owners[i] != rank_ ? 1 : 0;
  store.remove_flagged(foreign);
  // The list must not re-sort: the ghost rows follow the owned ones (sort_owned keeps locality).
  solver.neighbors().set_sort_interval(0);
  // Only the global rebuilds build the list (the DEM skips its own displacement test on N ranks,
  // DesHooks::rebuilds_neighbors): NEIGHBOR_SEARCH_N's interval does not apply here.
  solver.neighbors().set_rebuild_interval(0);
  build_ghosts_and_list(solver);
  apply_history(solver.neighbors(), store, solver.spring_payload(), solver.state_payload(), history,
                ghosts_->owned());
}

void DemParallel::sort_owned(des::ParticleStore& store) const {
  const std::size_t n = store.size();
  if (n < 2) return;
  std::array<double, 3> lo{}, inv{};
  std::array<std::size_t, 3> cells{};
  for (int a = 0; a < 3; ++a) {
    const std::size_t ua = static_cast<std::size_t>(a);
    lo[ua] = grid_.face_position(a, 0);
    const double length = grid_.face_position(a, grid_.cells(a)) - lo[ua];
    cells[ua] = static_cast<std::size_t>(std::clamp(std::floor(length / cutoff_), 1.0, 1e6));
    inv[ua] = static_cast<double>(cells[ua]) / length;
  }
  const double* c[3] = {store.real(des::Real::X), store.real(des::Real::Y), store.real(des::Real::Z)};
  std::vector<std::uint64_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t k[3];
    for (std::size_t a = 0; a < 3; ++a) {
      const double t = (c[a][i] - lo[a]) * inv[a];
      k[a] = !(t >= 0.0) ? 0 : std::min(cells[a] - 1, static_cast<std::size_t>(t));
    }
    key[i] = k[0] + cells[0] * (k[1] + cells[1] * k[2]);
  }
  std::vector<std::uint32_t> order(n);
  const std::uint64_t buckets = static_cast<std::uint64_t>(cells[0]) * cells[1] * cells[2];
  if (buckets <= std::max<std::uint64_t>(4096, 4 * static_cast<std::uint64_t>(n))) {
    // A counting sort (stable, as the sort below): the rebuilds do this for every owned particle.
    std::vector<std::uint32_t> start(static_cast<std::size_t>(buckets) + 1, 0);
    for (std::size_t i = 0; i < n; ++i) ++start[static_cast<std::size_t>(key[i]) + 1];
    for (std::size_t b = 0; b < static_cast<std::size_t>(buckets); ++b) start[b + 1] += start[b];
    for (std::size_t i = 0; i < n; ++i) order[start[static_cast<std::size_t>(key[i])]++] = static_cast<std::uint32_t>(i);
  } else {
    std::iota(order.begin(), order.end(), 0u);
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return key[a] < key[b]; });
  }
  store.permute(order);
}

void DemParallel::build_ghosts_and_list(des::DemSolver& solver) {
  des::ParticleStore& store = solver.particles();
  sort_owned(store);
  ghosts_ = std::make_unique<GhostParticles>(comm_, map_, grid_, store, distance_);
  const std::size_t owned = ghosts_->owned();
  if (!pairs_once_) {
    // DES_CROSS_RANK_PAIRS = 'TWICE': both ranks of a cross-rank pair compute it and keep their
    // own particle's half (no reverse message; the ghosts' forces and integration are thrown away).
    setup_exchange();
    solver.neighbors().set_paired_rows(owned);  // no ghost-ghost pairs
    solver.set_checked_rows(owned);
    solver.neighbors().build(store, solver.domain().search_box());
    remember_rebuild_positions(store);
    return;
  }
  // Every cross-rank pair is computed once (on the rank tfx_computes_cross_pair gives it to),
  // and the reaction goes back to the other owner (the reverse message). Only the owned
  // particles that are ghosts elsewhere can touch a ghost here or receive a reaction (a ghost's
  // partner here is within 2 r_max + skin of the ghost, which sits in one of its owner's cells:
  // it was sent there). They go first among the owned rows (still in cell order): once the sweep
  // has done their pairs, the ghosts' accumulators are complete and the message starts, while
  // the sweep goes on with the other rows, integrating them block by block; the first rows are
  // integrated after it.
  std::vector<std::uint8_t> exported(owned, 0);
  for (const std::vector<std::size_t>& rows : ghosts_->sent_rows())
    for (std::size_t row : rows) exported[row] = 1;
  std::vector<std::uint32_t> order;
  order.reserve(owned);
  for (std::size_t i = 0; i < owned; ++i)
    if (exported[i]) order.push_back(static_cast<std::uint32_t>(i));
  std::size_t receiving = order.size();
  for (std::size_t i = 0; i < owned; ++i)
    if (!exported[i]) order.push_back(static_cast<std::uint32_t>(i));
  ghosts_->permute_owned(store, order);
  setup_exchange();
  solver.neighbors().set_paired_rows(owned, true);  // no ghost-ghost pairs; owned-ghost on one rank
  solver.set_checked_rows(owned);  // the ghosts' owners remove them
  solver.neighbors().build(store, solver.domain().search_box());
  // The argument above, checked: should a later row have a ghost partner after all (a particle
  // outside its owner's cells), every owned row waits for the message instead.
  const auto offsets = solver.neighbors().offsets();
  const auto partners = solver.neighbors().partners();
  for (std::size_t i = receiving; i < owned && receiving < owned; ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k)
      if (partners[k] >= owned) {
        receiving = owned;
        break;
      }
  solver.set_copy_rows(receiving, owned);
  remember_rebuild_positions(store);
}

void DemParallel::remember_rebuild_positions(const des::ParticleStore& store) {
  const std::size_t owned = ghosts_->owned();
  const double *x = store.real(des::Real::X), *y = store.real(des::Real::Y), *z = store.real(des::Real::Z);
  x0_.assign(x, x + owned);
  y0_.assign(y, y + owned);
  z0_.assign(z, z + owned);
  ++rebuilds_;
}

std::vector<PairHistory> DemParallel::local_history(des::DemSolver& solver, bool owned_only,
                                                    std::vector<std::array<std::size_t, 2>>* pair_rows,
                                                    std::optional<std::size_t> own_rows,
                                                    const std::vector<std::uint8_t>* moving) const {
  des::NeighborList& list = solver.neighbors();
  const des::ParticleStore& store = solver.particles();
  const std::size_t owned = own_rows ? *own_rows : ghosts_ ? ghosts_->owned() : store.size();
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  const double* spring = list.payload(solver.spring_payload());
  const double* state = list.payload(solver.state_payload());
  const std::int64_t* id = store.integer(des::Int::Id);
  std::vector<PairHistory> out;
  const std::size_t rows = offsets.empty() ? 0 : offsets.size() - 1;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      const std::size_t j = partners[s];
      if (owned_only && i >= owned && j >= owned) continue;
      if (moving && !(i < owned && (*moving)[i]) && !(j < owned && (*moving)[j])) continue;
      const double* sp = spring + 3 * static_cast<std::size_t>(s);
      const double* st = state + 2 * static_cast<std::size_t>(s);
      if (sp[0] == 0.0 && sp[1] == 0.0 && sp[2] == 0.0 && st[0] == 0.0 && st[1] == 0.0) continue;
      PairHistory h;
      const bool forward = id[i] < id[j];
      h.lo = forward ? id[i] : id[j];
      h.hi = forward ? id[j] : id[i];
      const double sign = forward ? 1.0 : -1.0;
      h.values = {sign * sp[0], sign * sp[1], sign * sp[2], st[0], st[1]};
      out.push_back(h);
      if (pair_rows) pair_rows->push_back({i, j});
    }
  return out;
}

void DemParallel::apply_history(des::NeighborList& list, const des::ParticleStore& store, std::size_t spring_handle,
                                std::size_t state_handle, const std::vector<PairHistory>& entries, std::size_t owned,
                                MissingHistory missing) {
  if (entries.empty() && missing == MissingHistory::Keep) return;
  std::unordered_map<std::uint64_t, std::size_t> index;
  index.reserve(2 * entries.size());
  for (std::size_t e = 0; e < entries.size(); ++e) index.emplace(pair_key(entries[e].lo, entries[e].hi), e);
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  double* spring = list.payload(spring_handle);
  double* state = list.payload(state_handle);
  const std::int64_t* id = store.integer(des::Int::Id);
  const std::size_t rows = offsets.empty() ? 0 : offsets.size() - 1;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      const std::size_t j = partners[s];
      if (i >= owned && j >= owned) continue;  // a pair of two ghosts: nobody uses its history
      double* sp = spring + 3 * static_cast<std::size_t>(s);
      double* st = state + 2 * static_cast<std::size_t>(s);
      const auto found = index.find(pair_key(id[i], id[j]));
      if (found == index.end()) {
        if (missing == MissingHistory::Zero) sp[0] = sp[1] = sp[2] = st[0] = st[1] = 0.0;
        continue;
      }
      const PairHistory& h = entries[found->second];
      const double sign = id[i] < id[j] ? 1.0 : -1.0;
      sp[0] = sign * h.values[0];
      sp[1] = sign * h.values[1];
      sp[2] = sign * h.values[2];
      st[0] = h.values[3];
      st[1] = h.values[4];
    }
}

void DemParallel::rebuild(des::DemSolver& solver, std::size_t owned) {
  const double started = MPI_Wtime();
  des::ParticleStore& store = solver.particles();
  // Only the history of a pair with a particle that changes owner travels, to that particle's
  // new owner. Every other pair listed here after the rebuild was listed here before it (the
  // rank that lists a pair follows from its particles' owners), and the list carries its
  // history itself, by particle id, across the build (NeighborList payloads).
  // (After a removal the solver has rebuilt its list over the remaining rows: rows and list agree.)
  const std::vector<int> owners = particle_owners(map_, grid_, store, owned);
  std::vector<std::uint8_t> moving(owned, 0);
  for (std::size_t i = 0; i < owned; ++i) moving[i] = owners[i] != rank_ ? 1 : 0;
  std::vector<std::vector<double>> outgoing(static_cast<std::size_t>(size_));
  std::vector<std::array<std::size_t, 2>> rows;
  const std::vector<PairHistory> history = local_history(solver, true, &rows, owned, &moving);
  for (std::size_t k = 0; k < history.size(); ++k) {
    const auto [i, j] = rows[k];
    const int to_i = i < owned && moving[i] ? owners[i] : -1;
    const int to_j = j < owned && moving[j] ? owners[j] : -1;
    if (to_i >= 0) pack(history[k], outgoing[static_cast<std::size_t>(to_i)]);
    if (to_j >= 0 && to_j != to_i) pack(history[k], outgoing[static_cast<std::size_t>(to_j)]);
  }
  const std::vector<PairHistory> incoming = unpack(alltoallv(comm_, outgoing));
  if (owned == ghosts_->owned())
    ghosts_->drop(store);
  else
    store.resize(owned);  // particles were removed from the own rows: drop the ghosts after them
  const MigrationCounts moved = migrate_particles(comm_, map_, grid_, store, owners);  // rows [0, owned)
  migrated_ += static_cast<long>(moved.sent);
  build_ghosts_and_list(solver);
  apply_history(solver.neighbors(), store, solver.spring_payload(), solver.state_payload(), incoming,
                ghosts_->owned(), MissingHistory::Keep);
  rebuild_seconds_ += MPI_Wtime() - started;
}

namespace {
constexpr int kMismatch = 1, kDisplaced = 2, kFailed = 4, kRemoved = 8;  // exchange() flag bits
}  // namespace

void DemParallel::add_refresh_column(std::size_t column) {
  if (std::find(refresh_columns_.reals.begin(), refresh_columns_.reals.end(), column) != refresh_columns_.reals.end())
    return;
  refresh_columns_.reals.push_back(column);
  if (ghosts_) setup_exchange();  // collective: the message sizes change
}

void DemParallel::cover_range(des::DemSolver& solver, double gap) {
  // A pair within r_i + r_j + gap before the next global rebuild was within r_i + r_j + gap + skin
  // at it (every particle moves less than skin/2 in between), so its partner is within
  // 2 r_max + gap + skin of the owned particle's cell: a ghost here.
  const double wanted = (cutoff_ - skin_) + gap + skin_;
  if (!(wanted > distance_)) return;
  distance_ = wanted;
  if (ghosts_) rebuild(solver, ghosts_->owned());  // collective
}

void DemParallel::add_reverse_column(std::size_t column) {
  if (std::find(reverse_columns_.begin(), reverse_columns_.end(), column) != reverse_columns_.end()) return;
  reverse_columns_.push_back(column);
  if (ghosts_) setup_exchange();  // collective: the message sizes change
}

void DemParallel::reverse_add(des::DemSolver& solver, std::span<const std::size_t> columns) {
  des::ParticleStore& store = solver.particles();
  ghosts_->reverse_add(comm_, store, columns);
  for (std::size_t c : columns) std::fill(store.column(c) + ghosts_->owned(), store.column(c) + store.size(), 0.0);
}

// TWICE: no reverse message, so it does not widen the forward one.
std::size_t DemParallel::reverse_width() const { return pairs_once_ ? 6 + reverse_columns_.size() : 0; }

void DemParallel::setup_exchange() {
  const auto ranks = static_cast<std::size_t>(size_);
  const std::vector<std::vector<std::size_t>>& rows = ghosts_->sent_rows();
  const std::size_t width = refresh_columns_.reals.size(), back = reverse_width();
  sent_.assign(ranks, 0);
  held_.assign(ranks, 0);
  for (std::size_t r = 0; r < ranks; ++r) sent_[r] = static_cast<int>(rows[r].size());
  mpi_check(MPI_Alltoall(sent_.data(), 1, MPI_INT, held_.data(), 1, MPI_INT, comm_), "MPI_Alltoall");
  send_counts_.assign(ranks, 0);
  recv_counts_.assign(ranks, 0);
  send_offsets_.assign(ranks, 0);
  recv_offsets_.assign(ranks, 0);
  int send_total = 0, recv_total = 0;
  std::size_t ghosts = 0;
  // Both messages of a substep, the forward one (owners -> ghosts: x, v, omega, ...) and the
  // reverse one (ghosts -> owners: forces, torques, ...), have the same counts: each is sized
  // for the larger. A rank that stops early (agree) then meets either with a matching message,
  // and the flag word tells the others to stop.
  for (std::size_t r = 0; r < ranks; ++r) {
    const int forward_out = static_cast<int>(width) * sent_[r], reverse_out = static_cast<int>(back) * held_[r];
    const int forward_in = static_cast<int>(width) * held_[r], reverse_in = static_cast<int>(back) * sent_[r];
    send_counts_[r] = 1 + std::max(forward_out, reverse_out);
    recv_counts_[r] = 1 + std::max(forward_in, reverse_in);
    send_offsets_[r] = send_total;
    recv_offsets_[r] = recv_total;
    send_total += send_counts_[r];
    recv_total += recv_counts_[r];
    ghosts += static_cast<std::size_t>(held_[r]);
  }
  if (ghosts != ghosts_->ghosts())
    throw std::runtime_error("parallel DEM: the ghost counts per source do not add up to the ghost rows");
  send_buffer_.assign(static_cast<std::size_t>(send_total), 0.0);
  recv_buffer_.assign(static_cast<std::size_t>(recv_total), 0.0);
}

int DemParallel::send_and_receive() {
  const double started = MPI_Wtime();
  mpi_check(MPI_Alltoallv(send_buffer_.data(), send_counts_.data(), send_offsets_.data(), MPI_DOUBLE,
                          recv_buffer_.data(), recv_counts_.data(), recv_offsets_.data(), MPI_DOUBLE, comm_),
            "MPI_Alltoallv");
  message_seconds_ += MPI_Wtime() - started;
  int all = 0;
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r)
    all |= static_cast<int>(recv_buffer_[static_cast<std::size_t>(recv_offsets_[r])]);
  return all;
}

int DemParallel::exchange(const des::ParticleStore* store, int flags) {
  const auto ranks = static_cast<std::size_t>(size_);
  const std::vector<std::vector<std::size_t>>& rows = ghosts_->sent_rows();
  const std::size_t width = refresh_columns_.reals.size();
  std::vector<const double*> column(width, nullptr);
  if (store)
    for (std::size_t c = 0; c < width; ++c) column[c] = store->column(refresh_columns_.reals[c]);
  for (std::size_t r = 0; r < ranks; ++r) {
    double* out = send_buffer_.data() + send_offsets_[r];
    *out++ = static_cast<double>(flags);
    if (!store) continue;  // the peers get stale values they will not use (they stop)
    for (std::size_t row : rows[r])
      for (std::size_t c = 0; c < width; ++c) *out++ = column[c][row];
  }
  return send_and_receive();
}

bool DemParallel::after_substep(des::DemSolver& solver) {
  des::ParticleStore& store = solver.particles();
  std::size_t owned = ghosts_->owned();
  int flags = 0;
  // Particles that left through an outlet or escaped were removed from the own rows only (the
  // solver checks no ghost row, set_checked_rows): the ghosts still follow the remaining ones.
  // Every rank then rebuilds, which drops the removed particles' ghost copies elsewhere.
  if (store.size() != owned + ghosts_->ghosts()) {
    if (store.size() < ghosts_->ghosts() || store.size() > owned + ghosts_->ghosts()) {
      flags = kMismatch;
    } else {
      flags = kRemoved;
      owned = store.size() - ghosts_->ghosts();
    }
  }
  if (!flags) {
    const double limit = 0.25 * skin_ * skin_;  // NeighborList's rule: moved more than skin / 2
    const double *x = store.real(des::Real::X), *y = store.real(des::Real::Y), *z = store.real(des::Real::Z);
    double beyond = 0.0;
    for (std::size_t i = 0; i < owned; ++i) {
      const double dx = x[i] - x0_[i], dy = y[i] - y0_[i], dz = z[i] - z0_[i];
      beyond += dx * dx + dy * dy + dz * dz > limit ? 1.0 : 0.0;
    }
    if (beyond != 0.0) flags = kDisplaced;
  }
  // With rows removed here the sent rows are stale: the flag only (everybody rebuilds).
  const int all = exchange(flags == 0 || flags == kDisplaced ? &store : nullptr, flags);
  if (all & kFailed) {  // a peer's solver failed in this substep (its agree() met this call)
    collective_failure_ = true;
    return false;
  }
  if (all & kMismatch) {
    collective_failure_ = true;
    failure_ = "parallel DEM: a rank's particle rows no longer match its ghost layout (rows added by a hook?)";
    return false;
  }
  if (all & (kDisplaced | kRemoved)) {
    rebuild(solver, owned);
    return true;
  }
  // The ghost rows follow the owned ones, grouped by source rank in rank order (GhostParticles).
  const std::size_t width = refresh_columns_.reals.size();
  std::vector<double*> column(width);
  for (std::size_t c = 0; c < width; ++c) column[c] = store.column(refresh_columns_.reals[c]);
  std::size_t row = owned;
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r) {
    const double* in = recv_buffer_.data() + recv_offsets_[r] + 1;
    const auto count = static_cast<std::size_t>(held_[r]);
    for (std::size_t k = 0; k < count; ++k, ++row)
      for (std::size_t c = 0; c < width; ++c) column[c][row] = *in++;
  }
  return true;
}

std::vector<double*> DemParallel::reverse_columns(des::ParticleStore& store) const {
  std::vector<double*> out;
  for (des::Real c : {des::Real::FX, des::Real::FY, des::Real::FZ, des::Real::TX, des::Real::TY, des::Real::TZ})
    out.push_back(store.real(c));
  for (std::size_t c : reverse_columns_) out.push_back(store.column(c));
  return out;
}

void DemParallel::start_pair_force_exchange(des::DemSolver& solver, bool failed) {
  des::ParticleStore& store = solver.particles();
  const auto ranks = static_cast<std::size_t>(size_);
  const std::size_t owned = ghosts_->owned();
  if (!failed && store.size() != owned + ghosts_->ghosts()) {
    failure_ = "parallel DEM: a rank's particle rows no longer match its ghost layout before the reverse message";
    failed = true;
  }
  const std::vector<double*> column = reverse_columns(store);
  const std::size_t width = column.size();
  // The ghost rows follow the owned ones grouped by source rank: each group goes back to its
  // source in the order it came. A failed rank sends its flag only (the peers stop).
  std::size_t row = owned;
  for (std::size_t r = 0; r < ranks; ++r) {
    double* out = send_buffer_.data() + send_offsets_[r];
    *out++ = failed ? static_cast<double>(kFailed) : 0.0;
    if (failed) continue;
    for (int k = 0; k < held_[r]; ++k, ++row)
      for (std::size_t c = 0; c < width; ++c) *out++ = column[c][row];
  }
  mpi_check(MPI_Ialltoallv(send_buffer_.data(), send_counts_.data(), send_offsets_.data(), MPI_DOUBLE,
                           recv_buffer_.data(), recv_counts_.data(), recv_offsets_.data(), MPI_DOUBLE, comm_,
                           &reverse_request_),
            "MPI_Ialltoallv");
}

void DemParallel::progress_pair_force_exchange() {
  int done = 0;
  if (reverse_request_ != MPI_REQUEST_NULL)
    mpi_check(MPI_Test(&reverse_request_, &done, MPI_STATUS_IGNORE), "MPI_Test");
}

bool DemParallel::finish_pair_force_exchange(des::DemSolver& solver) {
  const double started = MPI_Wtime();
  mpi_check(MPI_Wait(&reverse_request_, MPI_STATUS_IGNORE), "MPI_Wait");
  message_seconds_ += MPI_Wtime() - started;
  int all = 0;
  for (std::size_t r = 0; r < static_cast<std::size_t>(size_); ++r)
    all |= static_cast<int>(recv_buffer_[static_cast<std::size_t>(recv_offsets_[r])]);
  if (all & kFailed) {
    collective_failure_ = true;  // every rank saw the flag: nobody calls agree() for this
    return false;
  }
  des::ParticleStore& store = solver.particles();
  const std::vector<double*> column = reverse_columns(store);
  const std::size_t width = column.size(), owned = ghosts_->owned();
  // Added in source-rank order and, per source, in the order of the rows sent there: the same
  // sums in every run.
  const std::vector<std::vector<std::size_t>>& sent = ghosts_->sent_rows();
  for (std::size_t r = 0; r < sent.size(); ++r) {
    const double* in = recv_buffer_.data() + recv_offsets_[r] + 1;
    for (std::size_t p : sent[r])
      for (std::size_t c = 0; c < width; ++c) column[c][p] += *in++;
  }
  // The module columns' ghost values were sent: zero them for the next substep.
  for (std::size_t c = 6; c < width; ++c) std::fill(column[c] + owned, column[c] + store.size(), 0.0);
  return true;
}

bool DemParallel::agree_before_substeps(bool ok) {
  // TWICE: no reverse message; a failed rank's agree() meets the peers' per-substep exchange.
  if (!pairs_once_) return ok;
  // Every rank calls this at the same point, so a plain reduction of one flag does.
  int failed = ok ? 0 : 1, any = 0;
  mpi_check(MPI_Allreduce(&failed, &any, 1, MPI_INT, MPI_MAX, comm_), "MPI_Allreduce");
  if (any == 0) return true;
  collective_failure_ = true;
  return false;
}

bool DemParallel::agree(bool ok) {
  // The same collective as after_substep's, so a rank that stopped inside its substeps meets
  // the others there.
  return (exchange(nullptr, ok ? 0 : kFailed) & kFailed) == 0;
}

std::string DemParallel::failure_text(const std::string& mine) {
  int candidate = mine.empty() ? size_ : rank_;
  int root = size_;
  mpi_check(MPI_Allreduce(&candidate, &root, 1, MPI_INT, MPI_MIN, comm_), "MPI_Allreduce");
  if (root == size_) return "a rank stopped without a message";
  long length = root == rank_ ? static_cast<long>(mine.size()) : 0;
  mpi_check(MPI_Bcast(&length, 1, MPI_LONG, root, comm_), "MPI_Bcast");
  std::string text = root == rank_ ? mine : std::string(static_cast<std::size_t>(length), ' ');
  mpi_check(MPI_Bcast(text.data(), static_cast<int>(length), MPI_CHAR, root, comm_), "MPI_Bcast");
  return root == 0 ? text : "rank " + std::to_string(root) + ": " + text;
}

std::vector<std::string> DemParallel::gather_lines(const std::vector<std::string>& mine) const {
  std::string packed;  // the lines, each ended by '\n'
  for (const std::string& line : mine) packed += line + '\n';
  int length = static_cast<int>(packed.size());
  std::vector<int> lengths(root() ? static_cast<std::size_t>(size_) : 0);
  mpi_check(MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, comm_), "MPI_Gather");
  std::vector<int> offsets(lengths.size(), 0);
  int total = 0;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    offsets[r] = total;
    total += lengths[r];
  }
  std::string all(static_cast<std::size_t>(total), '\0');
  mpi_check(MPI_Gatherv(packed.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0,
                        comm_),
            "MPI_Gatherv");
  std::vector<std::string> out;
  for (std::size_t r = 0; r < lengths.size(); ++r) {
    const std::string prefix = r == 0 ? "" : "rank " + std::to_string(r) + ": ";
    std::size_t at = static_cast<std::size_t>(offsets[r]);
    const std::size_t end = at + static_cast<std::size_t>(lengths[r]);
    while (at < end) {
      const std::size_t stop = all.find('\n', at);
      out.push_back(prefix + all.substr(at, stop - at));
      at = stop + 1;
    }
  }
  return out;
}

std::string DemParallel::rebalance_if_due(des::DemSolver& solver, double step_start, double time) {
  if (!rebalance_interval_) return "";
  if (!policy_) policy_.emplace(imbalance_threshold_, rebalance_interval_, step_start);
  if (!policy_->due(time)) return "";  // the same answer on every rank: the same time and interval
  const std::size_t owned = ghosts_->owned();
  // The work of the owned particles: 100 each and their contacts' share (the list and wall
  // states of the last substep). Its imbalance decides; METIS balances its per-cell sums.
  const auto local_work = [&](std::size_t rows) {
    const std::vector<std::int64_t> half =
        contact_weight_ > 0.0 ? listed_half_contacts(solver, rows) : std::vector<std::int64_t>(rows, 0);
    return particle_work(half, contact_weight_);
  };
  const std::vector<std::int64_t> work = local_work(owned);
  std::int64_t sum = 0;
  for (std::int64_t w : work) sum += w;
  const LoadReport before = gather_load(comm_, sum);
  char at[60];
  std::snprintf(at, sizeof at, "load check at t = %.6E s: ", time);
  const char* what = "work (100 per particle + contacts)";
  if (!policy_->decide(time, before)) return std::string(at) + format_load(before, what) + " (kept)";
  const std::vector<std::int64_t> counts = global_cell_counts(comm_, grid_, solver.particles(), owned);
  const std::vector<std::int64_t> per_cell = global_cell_counts(comm_, grid_, solver.particles(), owned, work);
  map_ = keep_owners(map_, metis_map(comm_, map_.cells(), cell_weights(per_cell), {}), counts);
  rebuild(solver, owned);  // routes the contact history to the new owners and migrates
  ++rebalances_;
  std::int64_t sum_after = 0;
  for (std::int64_t w : local_work(ghosts_->owned())) sum_after += w;
  const LoadReport after = gather_load(comm_, sum_after);
  char moved[80];
  std::snprintf(moved, sizeof moved, " above DLB_IMBALANCE = %.3g: re-partitioned (METIS), now ", imbalance_threshold_);
  return std::string(at) + format_load(before, what) + moved + format_load(after, what);
}

std::string DemParallel::summary(const des::DemSolver& solver) const {
  const LoadReport load = gather_load(comm_, static_cast<std::int64_t>(ghosts_->owned()));
  const std::int64_t migrated = sum_over_ranks(comm_, migrated_);
  const std::int64_t ghosts = sum_over_ranks(comm_, static_cast<std::int64_t>(ghosts_->ghosts()));
  const DemTotals t = totals(solver);
  // Wall time per rank, min and max over the ranks (a rank waiting for a slower one spends it in
  // the messages), and the contact evaluations per rank (what the pair sweep's balance is).
  const double evaluated = static_cast<double>(solver.stats().contacts);
  double mine[6] = {rebuild_seconds_, message_seconds_, -rebuild_seconds_, -message_seconds_, evaluated, -evaluated};
  double most[6] = {};
  mpi_check(MPI_Allreduce(mine, most, 6, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  char contacts[200];
  std::snprintf(contacts, sizeof contacts,
                "; last substep: %.0f contact evaluations on all ranks (per rank %.0f-%.0f) for %.0f contacts",
                t.evaluated, -most[5], most[4], t.contacts);
  char seconds[160];
  std::snprintf(seconds, sizeof seconds, "; wall time per rank in global rebuilds %.3g-%.3g s, in messages %.3g-%.3g s",
                -most[2], most[0], -most[3], most[1]);
  return "parallel DEM: " + format_load(load) + "; " + std::to_string(ghosts) + " ghost copies; " +
         std::to_string(rebuilds_) + " global rebuilds and " + std::to_string(migrated) +
         " migrations since the start" + contacts + seconds;
}

DemTotals DemParallel::totals(const des::DemSolver& solver) const {
  const des::ParticleStore& p = solver.particles();
  const std::size_t owned = ghosts_->owned();
  const double *vx = p.real(des::Real::VX), *vy = p.real(des::Real::VY), *vz = p.real(des::Real::VZ);
  const double *wx = p.real(des::Real::WX), *wy = p.real(des::Real::WY), *wz = p.real(des::Real::WZ);
  const double *m = p.real(des::Real::Mass), *inv_i = p.real(des::Real::InverseInertia);
  double local[7] = {static_cast<double>(owned), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  for (std::size_t i = 0; i < owned; ++i) {
    local[1] += m[i];
    local[2] += 0.5 * m[i] * (vx[i] * vx[i] + vy[i] * vy[i] + vz[i] * vz[i]) +
                0.5 / inv_i[i] * (wx[i] * wx[i] + wy[i] * wy[i] + wz[i] * wz[i]);
  }
  // Contacts as the serial DemStats counts them: touching pairs (each once: on the rank
  // tfx_computes_cross_pair gives it to, the only rank whose list holds a cross-rank pair under
  // 'ONCE') and wall contacts (per axis) of the last substep.
  const des::NeighborList& list = const_cast<des::DemSolver&>(solver).neighbors();
  const auto offsets = list.offsets();
  const auto partners = list.partners();
  const double* state = const_cast<des::NeighborList&>(list).payload(solver.state_payload());
  const std::int64_t* id = p.integer(des::Int::Id);
  double contacts = 0.0;
  const std::size_t rows = offsets.empty() ? 0 : offsets.size() - 1;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::uint32_t s = offsets[i]; s < offsets[i + 1]; ++s) {
      if (state[2 * static_cast<std::size_t>(s)] == 0.0) continue;
      const std::size_t j = partners[s];
      if (counts_here(i, j, owned, id)) contacts += 1.0;
    }
  for (int axis = 0; axis < 3; ++axis) {
    const std::optional<std::size_t> column = p.find_column(des::wall_state_column(axis));
    if (!column) continue;
    const double* st = p.column(*column);
    for (std::size_t i = 0; i < owned; ++i) contacts += st[i] != 0.0 ? 1.0 : 0.0;
  }
  local[3] = contacts;
  // Only own rows are removed (set_checked_rows): each removal is counted once, by its owner.
  local[4] = static_cast<double>(solver.stats().escapes);
  local[5] = static_cast<double>(solver.stats().outflows);
  local[6] = static_cast<double>(solver.stats().contacts);  // what this rank computed
  double sums[7] = {0, 0, 0, 0, 0, 0, 0};
  mpi_check(MPI_Allreduce(local, sums, 7, MPI_DOUBLE, MPI_SUM, comm_), "MPI_Allreduce");
  double max_local[2] = {solver.stats().max_overlap_ratio, static_cast<double>(owned)}, max_global[2] = {0.0, 0.0};
  mpi_check(MPI_Allreduce(max_local, max_global, 2, MPI_DOUBLE, MPI_MAX, comm_), "MPI_Allreduce");
  DemTotals t;
  t.particles = sums[0];
  t.mass = sums[1];
  t.kinetic_energy = sums[2];
  t.contacts = sums[3];
  t.max_overlap_ratio = max_global[0];
  t.particles_max = max_global[1];
  t.escapes = sums[4];
  t.outflows = sums[5];
  t.evaluated = sums[6];
  return t;
}

void DemParallel::gather(const des::ParticleStore& store, des::ParticleStore& into) const {
  const std::size_t owned = ghosts_->owned();
  std::vector<std::vector<std::size_t>> rows_to(static_cast<std::size_t>(size_));
  rows_to[0].resize(owned);
  std::iota(rows_to[0].begin(), rows_to[0].end(), std::size_t{0});
  const ColumnSelection all = ColumnSelection::all(store);
  const ReceivedRows received = exchange_rows(comm_, store, all, rows_to);
  std::int64_t next_local = store.next_id(), next = 0;
  mpi_check(MPI_Allreduce(&next_local, &next, 1, MPI_INT64_T, MPI_MAX, comm_), "MPI_Allreduce");
  if (rank_ != 0) return;
  into = store;
  into.resize(received.rows);
  write_rows(into, all, received, 0);
  into.set_next_id(next);
}

std::vector<PairHistory> DemParallel::restart_history(const des::DemSolver& solver) const {
  std::vector<std::array<std::size_t, 2>> rows;
  const std::vector<PairHistory> all = local_history(const_cast<des::DemSolver&>(solver), true, &rows);
  const std::size_t owned = ghosts_->owned();
  const std::int64_t* id = solver.particles().integer(des::Int::Id);
  std::vector<PairHistory> out;
  out.reserve(all.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    const auto [i, j] = rows[k];
    // A cross-rank pair may be in the list of both ranks ('TWICE'): one writes it.
    if (counts_here(i, j, owned, id)) out.push_back(all[k]);
  }
  return out;
}

}  // namespace tribofix::parallel
