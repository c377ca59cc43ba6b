#include "model/parallel/halo_exchange.h"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

#include "model/parallel/mpi_util.h"

namespace tribofix::parallel {
namespace {
constexpr int kHaloTag = 7101;
constexpr int kReverseTag = 7102;
}

HaloExchange::HaloExchange(MPI_Comm comm, const OwnershipMap& map, int layers, Stencil stencil) : layers_(layers) {
  if (layers < 1) throw std::invalid_argument("halo exchange: layers must be >= 1");
  const int rank = comm_rank(comm);
  if (map.ranks() != comm_size(comm))
    throw std::invalid_argument("halo exchange: a map of " + std::to_string(map.ranks()) + " ranks on a communicator of " +
                                std::to_string(comm_size(comm)));
  mpi_check(MPI_Comm_dup(comm, &comm_), "MPI_Comm_dup");

  owned_ = map.cells_of(rank);
  // Per foreign rank: the foreign cells we need (ghosts) and our cells it needs (sends).
  std::map<int, std::vector<std::size_t>> recv_cells, send_cells;
  for (std::size_t c : owned_) {
    const grid::CellIndex at = map.cell_index(c);
    for (int dk = -layers; dk <= layers; ++dk)
      for (int dj = -layers; dj <= layers; ++dj)
        for (int di = -layers; di <= layers; ++di) {
          if (di == 0 && dj == 0 && dk == 0) continue;
          if (stencil == Stencil::Faces && std::abs(di) + std::abs(dj) + std::abs(dk) > layers) continue;
          const int i = at.i + di, j = at.j + dj, k = at.k + dk;
          if (!map.inside(i, j, k)) continue;
          const std::size_t nb = map.cell_id(i, j, k);
          const int r = map.owner(nb);
          if (r == rank) continue;
          recv_cells[r].push_back(nb);
          send_cells[r].push_back(c);
        }
  }
  local_of_.assign(map.cell_count(), -1);
  for (std::size_t l = 0; l < owned_.size(); ++l) local_of_[owned_[l]] = static_cast<std::int64_t>(l);
  // Ghost and send lists: sorted, unique; ranks in increasing order (std::map).
  for (auto& [r, cells] : recv_cells) {
    std::sort(cells.begin(), cells.end());
    cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
    Link link;
    link.rank = r;
    link.recv_offset = owned_.size() + ghosts_.size();
    link.recv_count = cells.size();
    for (std::size_t g : cells) {
      local_of_[g] = static_cast<std::int64_t>(owned_.size() + ghosts_.size());
      ghosts_.push_back(g);
    }
    std::vector<std::size_t>& send = send_cells[r];
    std::sort(send.begin(), send.end());
    send.erase(std::unique(send.begin(), send.end()), send.end());
    for (std::size_t g : send) link.send.push_back(static_cast<std::size_t>(local_of_[g]));
    neighbours_.push_back(r);
    links_.push_back(std::move(link));
  }
  send_buffers_.resize(links_.size());
}

HaloExchange::~HaloExchange() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (comm_ != MPI_COMM_NULL && !finalized) MPI_Comm_free(&comm_);
}

void HaloExchange::exchange(std::span<double> field, int components) const {
  if (components < 1) throw std::invalid_argument("halo exchange: components must be >= 1");
  const auto width = static_cast<std::size_t>(components);
  if (field.size() != local_count() * width)
    throw std::invalid_argument("halo exchange: field of " + std::to_string(field.size()) + " values, expected " +
                                std::to_string(local_count() * width));
  std::vector<MPI_Request> requests;
  requests.reserve(2 * links_.size());
  for (const Link& link : links_) {
    const std::size_t count = link.recv_count * width;
    if (count > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::invalid_argument("halo exchange: message too large");
    requests.emplace_back();
    mpi_check(MPI_Irecv(field.data() + link.recv_offset * width, static_cast<int>(count), MPI_DOUBLE, link.rank,
                        kHaloTag, comm_, &requests.back()),
              "MPI_Irecv");
  }
  for (std::size_t l = 0; l < links_.size(); ++l) {
    const Link& link = links_[l];
    std::vector<double>& buffer = send_buffers_[l];
    buffer.resize(link.send.size() * width);
    for (std::size_t s = 0; s < link.send.size(); ++s)
      std::copy_n(field.data() + link.send[s] * width, width, buffer.data() + s * width);
    requests.emplace_back();
    mpi_check(MPI_Isend(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, link.rank, kHaloTag, comm_,
                        &requests.back()),
              "MPI_Isend");
  }
  mpi_check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
}

void HaloExchange::reverse_add(std::span<double> field, int components) const {
  if (components < 1) throw std::invalid_argument("halo reverse_add: components must be >= 1");
  const auto width = static_cast<std::size_t>(components);
  if (field.size() != local_count() * width)
    throw std::invalid_argument("halo reverse_add: field of " + std::to_string(field.size()) + " values, expected " +
                                std::to_string(local_count() * width));
  std::vector<MPI_Request> requests;
  requests.reserve(2 * links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) {
    std::vector<double>& buffer = send_buffers_[l];
    buffer.assign(links_[l].send.size() * width, 0.0);
    if (buffer.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
      throw std::invalid_argument("halo reverse_add: message too large");
    requests.emplace_back();
    mpi_check(MPI_Irecv(buffer.data(), static_cast<int>(buffer.size()), MPI_DOUBLE, links_[l].rank, kReverseTag,
                        comm_, &requests.back()),
              "MPI_Irecv");
  }
  for (const Link& link : links_) {
    requests.emplace_back();
    mpi_check(MPI_Isend(field.data() + link.recv_offset * width, static_cast<int>(link.recv_count * width), MPI_DOUBLE,
                        link.rank, kReverseTag, comm_, &requests.back()),
              "MPI_Isend");
  }
  mpi_check(MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
  for (std::size_t l = 0; l < links_.size(); ++l)
    for (std::size_t s = 0; s < links_[l].send.size(); ++s)
      for (std::size_t c = 0; c < width; ++c) field[links_[l].send[s] * width + c] += send_buffers_[l][s * width + c];
}

}  // namespace tribofix::parallel
