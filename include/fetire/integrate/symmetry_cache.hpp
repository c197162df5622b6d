#pragma once
/// \file
/// SymmetryCache: the Newton-matrix strategy "Newton matrices by symmetry phase"
/// (docs/theory/integrators.md). For a SymmetricSystem (a tire rolling steadily, its Newton
/// matrix changing only as the patch moves through the mesh) up to `capacity` factorised
/// matrices are kept with the phase p_f at which each was made; a step at phase p uses the
/// one with p - p_f nearest an integer k, within the phase tolerance, carried over by the
/// system's maps: S^-1 at the moved state = DPhi_k S_f^-1 Psi_k^-1
/// (symmetry_map_correction, symmetry_map_residual). A matrix is renewed when Newton
/// converges slowly with it or the step changed; the least recently used one makes room.

#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "fetire/core/klu_solver.hpp"
#include "fetire/integrate/integrator.hpp"
#include "fetire/integrate/second_order_system.hpp"

namespace fetire::integrate {

class SymmetryCache {
public:
  /// A kept matrix and where it was made.
  struct Entry {
    KluSolver solver;
    Eigen::VectorXd q;  ///< the coordinates it was made at
    bool valid = false;
    double phase = 0.0, step = 0.0;
    double rate_factor = 20.0, rate_step = 0.0;  ///< Newton's contraction measured with it, and at which step
    long long last_used = 0;                      ///< the integrator's step count when last used
  };

  SymmetryCache(int capacity, double phase_tolerance, double step_change)
      : capacity_(capacity), phase_tolerance_(phase_tolerance), step_change_(step_change) {
    entries_.reserve(static_cast<std::size_t>(capacity));
  }

  /// Forgets every matrix (a restart).
  void clear() {
    entries_.clear();
    current_ = -1;
    attempt_entry_ = -1;
  }

  /// A new step attempt: no matrix chosen for it yet.
  void begin_attempt() { attempt_entry_ = -1; }

  /// The matrix for a step at `phase` with step h: the one made at a step within the step
  /// change whose phase differs from `phase` by nearly an integer k, the nearest; it becomes
  /// current, shifted by k. Null when none is within the phase tolerance.
  Entry* choose(double phase, double h, long long step_count, IntegratorStatistics& statistics) {
    int best = -1;
    double best_distance = phase_tolerance_;
    for (std::size_t i = 0; i < entries_.size(); ++i) {
      const Entry& entry = entries_[i];
      if (!entry.valid || std::abs(h / entry.step - 1.0) > step_change_) continue;
      const double offset = phase - entry.phase;
      const double distance = std::abs(offset - std::round(offset));
      if (distance <= best_distance) {
        best = static_cast<int>(i);
        best_distance = distance;
      }
    }
    if (best < 0) return nullptr;
    Entry& entry = entries_[static_cast<std::size_t>(best)];
    current_ = attempt_entry_ = best;
    shift_ = static_cast<int>(std::lround(phase - entry.phase));
    entry.last_used = step_count;
    if (shift_ != 0) ++statistics.symmetric_reuses;
    return &entry;
  }

  /// Where the next factorisation goes: the matrix this attempt started with (it converged
  /// slowly), else a new entry (analysed like `analysed`, whose ordering serves all), else
  /// the least recently used. It becomes current, unshifted, and invalid until made().
  Entry& slot_for_factorization(const KluSolver& analysed, double phase, const Eigen::VectorXd& q,
                                long long step_count) {
    std::size_t slot = 0;
    if (attempt_entry_ >= 0) {
      slot = static_cast<std::size_t>(attempt_entry_);
    } else if (entries_.size() < static_cast<std::size_t>(capacity_)) {
      entries_.emplace_back();
      slot = entries_.size() - 1;
      entries_[slot].solver.analyze_like(analysed);
    } else {
      for (std::size_t i = 1; i < entries_.size(); ++i)
        if (entries_[i].last_used < entries_[slot].last_used) slot = i;
    }
    Entry& entry = entries_[slot];
    entry.valid = false;
    entry.phase = std::isfinite(phase) ? phase : 0.0;
    entry.q = q;
    entry.last_used = step_count;
    current_ = attempt_entry_ = static_cast<int>(slot);
    shift_ = 0;
    return entry;
  }

  /// The current matrix (chosen or being made), or null before any.
  Entry* current() { return current_ < 0 ? nullptr : &entries_[static_cast<std::size_t>(current_)]; }

  /// x <- S^-1 x with the current matrix S_f made k periods ago: DPhi_k S_f^-1 Psi_k^-1 x
  /// through the system's maps, `shifted` a workspace.
  template <SymmetricSystem System>
  void solve(const System& system, Eigen::VectorXd& x, Eigen::VectorXd& shifted) {
    Entry& entry = entries_[static_cast<std::size_t>(current_)];
    if (shift_ == 0) {
      entry.solver.solve(x);
      return;
    }
    system.symmetry_map_residual(shift_, entry.q, x, shifted);
    entry.solver.solve(shifted);
    system.symmetry_map_correction(shift_, entry.q, shifted, x);
  }

private:
  int capacity_;
  double phase_tolerance_, step_change_;
  std::vector<Entry> entries_;
  int current_ = -1, attempt_entry_ = -1, shift_ = 0;
};

} // namespace fetire::integrate
