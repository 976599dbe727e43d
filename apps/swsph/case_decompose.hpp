#pragma once
/// \file case_decompose.hpp
/// `mpirun -np N swsph decompose CASE [--method bisection|hilbert] [--weight particles|neighbours] [--out DIR]
/// [--check]`: the set-up of a case split among N ranks as a distributed run splits it. Every rank builds the
/// case (the set-up is deterministic, so every rank builds the same particles), hands its share to the
/// decomposition (Zoltan, engine/decomposition.hpp), migrates every fluid row to its owner, then copies to each
/// rank the halo its particles' supports reach (radius = kernel support × the largest search smoothing length ×
/// the search skin, the width a distributed step's pair passes need). Rank 0 prints, per rank, the particles
/// owned, the halo received, the bytes and times of partition, migration and halo, the load imbalance and the
/// transport's measured latency and bandwidth; DIR/decompose.json holds the same figures (docs/scaling.md
/// uses them). --check verifies on every rank that every fluid particle within the halo radius of an owned
/// particle is present (owned or halo), against the whole set. With one rank (no mpirun) it reports one part.

#include <string>
#include <vector>

#include "engine/comm.hpp"

namespace swsph::apps {

/// Options of `swsph decompose`.
struct case_decompose_options {
  std::string case_path;
  std::string out_dir;  ///< default out/<case name>/decompose
  std::vector<std::string> overrides;
  std::string method = "bisection";
  std::string weight = "particles";  ///< or "neighbours": each particle's fluid neighbour count + 1 (its pair cost)
  bool check = false;
  int threads = 1;
};

/// Runs the decomposition on every rank of `comm` (collective); returns the exit status (0, or 3 when --check
/// finds a missing halo particle). Throws engine::input_error for a bad case or option.
int run_case_decompose(const case_decompose_options& o, engine::communicator& comm);

}  // namespace swsph::apps
