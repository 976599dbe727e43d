/// \file decomposition_zoltan.cpp
/// The Hilbert-curve decomposition over MPI, by Zoltan (Boman et al., "The Zoltan and Isorropia parallel
/// toolkits for combinatorial scientific computing", Scientific Programming 20, 2012): HSFC (Hilbert
/// space-filling curve, the curve cut into ranges of equal weight), with the cuts kept so
/// that any point or box can be assigned afterwards (Zoltan_LB_Point_PP_Assign, Zoltan_LB_Box_PP_Assign).
/// The points are handed to Zoltan sorted by id, so the partition never depends on the caller's order, and
/// every owner comes from the kept cuts, so a point on a cut has one owner whoever asks.

#include <zoltan.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

#include "engine/comm_mpi.hpp"
#include "engine/decomposition.hpp"

namespace swsph::engine {

namespace {

/// The points of one partition call, in id order (Zoltan's callbacks read them).
struct point_view {
  int dim = 2;
  std::vector<std::size_t> order;  // caller index of the k-th point in id order
  std::span<const double> x, y, w;
  std::span<const std::uint64_t> id;
};

int num_obj(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<int>(static_cast<point_view*>(data)->order.size());
}

void obj_list(void* data, int num_gid, int num_lid, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int wgt_dim, float* wgts,
              int* ierr) {
  auto& p = *static_cast<point_view*>(data);
  for (std::size_t k = 0; k < p.order.size(); ++k) {
    const std::uint64_t id = p.id[p.order[k]];
    gids[k * static_cast<std::size_t>(num_gid)] = static_cast<ZOLTAN_ID_TYPE>(id >> 32);
    gids[k * static_cast<std::size_t>(num_gid) + 1] = static_cast<ZOLTAN_ID_TYPE>(id & 0xffffffffu);
    lids[k * static_cast<std::size_t>(num_lid)] = static_cast<ZOLTAN_ID_TYPE>(k);
    if (wgt_dim > 0) wgts[k] = static_cast<float>(p.w[p.order[k]]);
  }
  *ierr = ZOLTAN_OK;
}

int num_geom(void* data, int* ierr) {
  *ierr = ZOLTAN_OK;
  return static_cast<point_view*>(data)->dim;
}

void geom_multi(void* data, int, int num_lid, int num_obj, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int num_dim,
                double* coords, int* ierr) {
  auto& p = *static_cast<point_view*>(data);
  for (int k = 0; k < num_obj; ++k) {
    const std::size_t i = p.order[lids[static_cast<std::size_t>(k * num_lid)]];
    coords[k * num_dim] = p.x[i];
    if (num_dim > 1) coords[k * num_dim + 1] = p.y[i];
  }
  *ierr = ZOLTAN_OK;
}

class zoltan_decomposition final : public decomposition {
 public:
  zoltan_decomposition(mpi_communicator& comm, int dim) : comm_(comm), dim_(dim) {
    static const bool initialised = [] {
      float version = 0;
      return Zoltan_Initialize(0, nullptr, &version) == ZOLTAN_OK;
    }();
    if (!initialised) throw std::runtime_error("Zoltan_Initialize failed");
    zz_ = Zoltan_Create(comm.native());
    if (!zz_) throw std::runtime_error("Zoltan_Create failed");
    set("DEBUG_LEVEL", "0");
    set("LB_METHOD", "HSFC");
    set("NUM_GID_ENTRIES", "2");
    set("NUM_LID_ENTRIES", "1");
    set("OBJ_WEIGHT_DIM", "1");
    set("RETURN_LISTS", "NONE");   // owners come from the cuts (owner_of)
    set("KEEP_CUTS", "1");         // point and box assignment afterwards
    set("IMBALANCE_TOL", "1.02");
    Zoltan_Set_Num_Obj_Fn(zz_, num_obj, &points_);
    Zoltan_Set_Obj_List_Fn(zz_, obj_list, &points_);
    Zoltan_Set_Num_Geom_Fn(zz_, num_geom, &points_);
    Zoltan_Set_Geom_Multi_Fn(zz_, geom_multi, &points_);
  }
  ~zoltan_decomposition() override { Zoltan_Destroy(&zz_); }
  void set(const char* key, const char* value) {
    if (Zoltan_Set_Param(zz_, key, value) != ZOLTAN_OK)
      throw std::runtime_error(std::string("Zoltan: parameter ") + key + " = " + value + " refused");
  }
  zoltan_decomposition(const zoltan_decomposition&) = delete;
  zoltan_decomposition& operator=(const zoltan_decomposition&) = delete;

  std::vector<int> partition(std::span<const double> x, std::span<const double> y, std::span<const double> w,
                             std::span<const std::uint64_t> id) override {
    if (x.size() != id.size() || w.size() != id.size() || (dim_ == 2 && y.size() != id.size()))
      throw std::invalid_argument("decomposition::partition: columns of different lengths");
    points_.dim = dim_;
    points_.x = x;
    points_.y = y;
    points_.w = w;
    points_.id = id;
    points_.order.resize(id.size());
    std::iota(points_.order.begin(), points_.order.end(), std::size_t{0});
    std::sort(points_.order.begin(), points_.order.end(), [&](std::size_t a, std::size_t b) { return id[a] < id[b]; });
    int changes = 0, num_gid = 0, num_lid = 0, num_import = 0, num_export = 0;
    ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr, export_lids = nullptr;
    int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr, *export_parts = nullptr;
    const int rc = Zoltan_LB_Partition(zz_, &changes, &num_gid, &num_lid, &num_import, &import_gids, &import_lids,
                                       &import_procs, &import_parts, &num_export, &export_gids, &export_lids,
                                       &export_procs, &export_parts);
    if (rc != ZOLTAN_OK) throw std::runtime_error("Zoltan_LB_Partition failed (code " + std::to_string(rc) + ")");
    Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
    Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
    // The owner of a point is what the cuts say (point assignment), also for points lying on a cut, which a
    // partition may put on either side: migration and halos then agree with the partition by construction.
    std::vector<int> owner(id.size());
    for (std::size_t i = 0; i < id.size(); ++i) owner[i] = owner_of(x[i], dim_ == 2 ? y[i] : 0.0);
    points_ = point_view{};
    ++partitions_;
    return owner;
  }

  int owner_of(double x, double y) const override {
    double c[3] = {x, y, 0};
    int proc = -1, part = -1;
    if (Zoltan_LB_Point_PP_Assign(zz_, c, &proc, &part) != ZOLTAN_OK || part < 0)
      throw std::runtime_error("Zoltan_LB_Point_PP_Assign failed (no partition yet?)");
    return part;
  }

  std::vector<int> ranks_meeting(double x0, double y0, double x1, double y1) const override {
    std::vector<int> procs(static_cast<std::size_t>(comm_.size())), parts(static_cast<std::size_t>(comm_.size()));
    int nprocs = 0, nparts = 0;
    if (dim_ == 1) y0 = y1 = 0;
    if (Zoltan_LB_Box_PP_Assign(zz_, x0, y0, 0, x1, y1, 0, procs.data(), &nprocs, parts.data(), &nparts) != ZOLTAN_OK)
      throw std::runtime_error("Zoltan_LB_Box_PP_Assign failed (no partition yet?)");
    parts.resize(static_cast<std::size_t>(nparts));
    std::sort(parts.begin(), parts.end());
    parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
    return parts;
  }

  decomposition_method method() const override { return decomposition_method::hilbert; }
  std::uint64_t partitions() const override { return partitions_; }

 private:
  mpi_communicator& comm_;
  int dim_;
  Zoltan_Struct* zz_ = nullptr;
  point_view points_;
  std::uint64_t partitions_ = 0;
};

}  // namespace

std::unique_ptr<decomposition> make_decomposition(communicator& comm, int dim, decomposition_method method) {
  if (dim != 1 && dim != 2) throw std::invalid_argument("decomposition: dimension must be 1 or 2");
  if (comm.size() == 1) return make_single_part(method);
  if (method == decomposition_method::bisection) return make_bisection(comm, dim);
  auto* mpi = dynamic_cast<mpi_communicator*>(&comm);
  if (!mpi) throw std::runtime_error("decomposition: more than one rank needs the MPI communicator");
  return std::make_unique<zoltan_decomposition>(*mpi, dim);
}

}  // namespace swsph::engine
