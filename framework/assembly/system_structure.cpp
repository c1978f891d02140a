// System: the sparsity structure of the Jacobian, found from each component's own
// residual, and the column colouring of each component's local block.

#include <algorithm>
#include <array>
#include <random>

#include "framework/assembly/system.hpp"
#include "framework/core/interruption.hpp"
#include "framework/core/local_jacobian.hpp"

namespace hpsim {

void System::build_pattern() {
  for (std::size_t c = 0; c < slots_.size(); ++c) {
    detect_structure(c);
    if (c % 1024 == 1023) throw_if_interrupted("while finding the Jacobian's structure");
  }
  assemble_pattern();
}

void System::detect_structure(std::size_t slot_index) {
  Slot& slot = slots_[slot_index];
  const std::size_t num_vars = slot.global_var.size();
  const std::size_t num_rows = slot.global_row.size();
  slot.structure.assign(num_rows * num_vars, 0);
  const auto mark = [&](int row, int var, double value) {
    if (value != 0.0) slot.structure[static_cast<std::size_t>(row) * num_vars + var] = 1;
  };
  const double t = model_.settings.t_start;
  for (const std::vector<double>& modes : reachable_modes(slot_index)) {
    sample_structure(slot_index, t, modes.data(), mark);
  }
}

std::vector<std::vector<double>> System::reachable_modes(std::size_t slot_index) {
  // The start modes and those its switches lead to, firing each zero crossing of each
  // mode found so far (a tyre's contact, a valve open or shut), a few at most.
  constexpr std::size_t kMostModes = 8;
  const Slot& slot = slots_[slot_index];
  const Declaration& declaration = slot.component->declaration();
  const auto first = modes_.begin() + slot.mode_offset;
  std::vector<std::vector<double>> found{
      std::vector<double>(first, first + static_cast<std::ptrdiff_t>(declaration.modes.size()))};
  gather(slot, start_y_.data(), start_yp_.data());
  for (std::size_t k = 0; k < found.size() && found.size() < kMostModes; ++k) {
    for (std::size_t crossing = 0; crossing < declaration.zero_crossings.size(); ++crossing) {
      std::vector<double> next = found[k];
      const LocalState state(slot.layout, model_.settings.t_start, local_y_.data(),
                             local_yp_.data(), local_r_.data(), found[k].data(), nullptr);
      Modes modes(next);
      try {
        slot.component->on_zero_crossing(static_cast<int>(crossing), 1, state, modes);
      } catch (...) {
        continue;  // the run reports it if the switch ever happens
      }
      if (std::find(found.begin(), found.end(), next) == found.end() && found.size() < kMostModes)
        found.push_back(std::move(next));
    }
  }
  return found;
}

namespace {

// A small random engine (Steele, Lea and Flood's SplitMix64): one word of state, so one
// per component costs nothing to seed, unlike a Mersenne twister's 312.
class SplitMix64 {
 public:
  using result_type = std::uint64_t;
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }
  result_type operator()() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

}  // namespace

template <class Mark>
void System::sample_structure(std::size_t slot_index, double t, const double* modes, Mark& mark) {
  Slot& slot = slots_[slot_index];
  const std::size_t num_vars = slot.global_var.size();
  const Component& component = *slot.component;
  // The same states for every run of a model: the pattern, and so the factorization's
  // rounding, never differ between runs.
  SplitMix64 random(0x5eed + slot_index);
  std::normal_distribution<double> normal;
  // The start state, then states in mirrored pairs around it (start +- delta), so that a
  // law branching on a sign (a load clipped at 0) shows both branches; deltas of a tenth,
  // a half and twice the nominal values in turn, so that a law saturating near its nominal
  // value (a spool at its stroke) is seen inside and beyond; until a few pairs in a row
  // add nothing, so a law whose branches hide entries gets more states.
  constexpr int kQuietPairs = 3, kMostPairs = 16;
  constexpr std::array<double, 3> kSpreads = {0.1, 0.5, 2.0};
  std::vector<double> delta_y(num_vars, 0.0), delta_yp(num_vars, 0.0);
  int quiet = 0;
  for (int sample = 0; sample < 2 * kMostPairs + 1 && quiet < 2 * kQuietPairs; ++sample) {
    const auto before = std::count(slot.structure.begin(), slot.structure.end(), 1);
    const bool mirrored = sample % 2 == 0 && sample > 0;
    for (std::size_t j = 0; j < num_vars; ++j) {
      const int unknown = slot.global_var[j];
      if (sample > 0 && !mirrored) {
        const double spread = kSpreads[static_cast<std::size_t>(sample / 2) % kSpreads.size()];
        delta_y[j] = spread * nominal_[unknown] * normal(random);
        delta_yp[j] = spread * nominal_[unknown] * normal(random);
      }
      const double sign = mirrored ? -1.0 : 1.0;
      local_y_[j] = start_y_[unknown] + sign * delta_y[j];
      local_yp_[j] = start_yp_[unknown] + sign * delta_yp[j];
    }
    // An irrational-looking cj: dF/dy and cj dF/dy' do not cancel by accident.
    const double cj = sample == 0 ? 1.0 : 1.0 + 971.3 * std::fabs(normal(random));
    try {
      // With a settle's damping too: a component that damps itself then has entries more.
      if (num_vars <= 4) {
        evaluate_local_jacobian(component, slot.layout, t, local_y_.data(), local_yp_.data(), modes,
                                cj, small_y_, small_yp_, small_r_, mark, 1.0);
      } else {
        evaluate_local_jacobian(component, slot.layout, t, local_y_.data(), local_yp_.data(), modes,
                                cj, large_y_, large_yp_, large_r_, mark, 1.0);
      }
    } catch (const InterruptedError&) {
      throw;
    } catch (...) {
      // A state the component cannot take (a sqrt of a negative value it guards by
      // throwing) says nothing about the structure; the run finds any entry missed here.
    }
    quiet = std::count(slot.structure.begin(), slot.structure.end(), 1) > before ? 0 : quiet + 1;
  }
}

void System::assemble_pattern() {
  const std::size_t n = start_y_.size();
  std::vector<std::vector<std::int64_t>> rows_of_column(n);
  // The settle's damping goes on the diagonal of each damped velocity. No other entry is
  // added: an entry that is structurally there but always 0 (an imposer's equation on its
  // own flow) would let KLU's block-triangular ordering pivot on it.
  for (int var : damped_) rows_of_column[var].push_back(var);
  for (const Slot& slot : slots_) {
    const std::size_t num_vars = slot.global_var.size();
    for (std::size_t i = 0; i < slot.global_row.size(); ++i) {
      for (std::size_t j = 0; j < num_vars; ++j) {
        if (slot.structure[i * num_vars + j])
          rows_of_column[slot.global_var[j]].push_back(slot.global_row[i]);
      }
    }
  }
  column_starts_.assign(n + 1, 0);
  row_indices_.clear();
  for (std::size_t col = 0; col < n; ++col) {
    auto& rows = rows_of_column[col];
    std::sort(rows.begin(), rows.end());
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    column_starts_[col + 1] = column_starts_[col] + static_cast<std::int64_t>(rows.size());
    row_indices_.insert(row_indices_.end(), rows.begin(), rows.end());
  }
  for (Slot& slot : slots_) {
    const std::size_t num_rows = slot.global_row.size();
    const std::size_t num_vars = slot.global_var.size();
    slot.jacobian_position.assign(num_rows * num_vars, -1);
    for (std::size_t i = 0; i < num_rows; ++i) {
      for (std::size_t j = 0; j < num_vars; ++j) {
        if (!slot.structure[i * num_vars + j]) continue;
        const int col = slot.global_var[j];
        const auto first = row_indices_.begin() + column_starts_[col];
        const auto last = row_indices_.begin() + column_starts_[col + 1];
        slot.jacobian_position[i * num_vars + j] =
            std::lower_bound(first, last, slot.global_row[i]) - row_indices_.begin();
      }
    }
  }
  damped_position_.clear();
  for (int var : damped_) damped_position_.push_back(diagonal_position(var));
  for (Slot& slot : slots_) colour_columns(slot);
}

// Greedy colouring, variables in order: each takes the first colour none of whose
// variables has an entry in one of its rows.
void System::colour_columns(Slot& slot) {
  const std::size_t num_rows = slot.global_row.size();
  const std::size_t num_vars = slot.global_var.size();
  std::vector<std::vector<char>> rows_taken;  // colour -> row -> taken
  slot.colour_of_var.assign(num_vars, -1);
  for (std::size_t j = 0; j < num_vars; ++j) {
    std::size_t colour = 0;
    for (; colour < rows_taken.size(); ++colour) {
      bool clash = false;
      for (std::size_t i = 0; i < num_rows && !clash; ++i)
        clash = slot.structure[i * num_vars + j] && rows_taken[colour][i];
      if (!clash) break;
    }
    if (colour == rows_taken.size()) rows_taken.emplace_back(num_rows, 0);
    for (std::size_t i = 0; i < num_rows; ++i)
      if (slot.structure[i * num_vars + j]) rows_taken[colour][i] = 1;
    slot.colour_of_var[j] = static_cast<int>(colour);
  }
  slot.num_colours = static_cast<int>(rows_taken.size());
  slot.var_of_row_colour.assign(num_rows * rows_taken.size(), -1);
  for (std::size_t i = 0; i < num_rows; ++i) {
    for (std::size_t j = 0; j < num_vars; ++j) {
      if (slot.structure[i * num_vars + j])
        slot.var_of_row_colour[i * rows_taken.size() + slot.colour_of_var[j]] = static_cast<int>(j);
    }
  }
  slot.coloured_jacobians = 0;
}

}  // namespace hpsim
