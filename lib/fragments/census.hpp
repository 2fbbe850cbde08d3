// The fragment census of a running model (docs/fragments.md, "Census"): at every output of a
// run, how many fragments have L_c at or above chosen sizes, the fraction of bonds broken and
// the largest fragment's mass, so that a user sees whether the fragment count has settled by
// the end time without writing the whole state at every output. Stored as /census.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/h5.hpp"

namespace shard::fragments {

class Census {
 public:
  Census() = default;
  // Counts at L_c >= each of `lc` (m, positive, increasing).
  explicit Census(std::vector<double> lc);

  // One row from the model's present state: the fragments exactly as shard-fragments
  // catalogues them (same labels, same L_c), the FEM nodes among them with `mesh` (a run that
  // moves the mesh).
  void sample(const Model& model, bool mesh);

  [[nodiscard]] bool empty() const { return lc_.empty(); }
  [[nodiscard]] std::size_t rows() const { return time_.size(); }
  [[nodiscard]] const std::vector<double>& lc() const { return lc_; }
  [[nodiscard]] const std::vector<double>& time() const { return time_; }
  // count()[k][row]: fragments with L_c >= lc()[k].
  [[nodiscard]] const std::vector<std::vector<std::int64_t>>& count() const { return count_; }
  [[nodiscard]] const std::vector<std::int64_t>& fragments() const { return fragments_; }
  [[nodiscard]] const std::vector<double>& broken_bond_fraction() const { return broken_fraction_; }
  [[nodiscard]] const std::vector<double>& largest_mass() const { return largest_mass_; }

  // /census: lc[K], time[T], one count column per size named by column(), fragments[T],
  // broken_bond_fraction[T], largest_fragment_mass[T]; attribute columns (the count names).
  void write(h5::File& file) const;
  // The census a file holds, or an empty one; InputError when its datasets disagree.
  static Census read(const h5::File& file);
  // Name of the count column of size lc: "n_lc_ge_2mm".
  static std::string column(double lc);

 private:
  std::vector<double> lc_, time_, broken_fraction_, largest_mass_;
  std::vector<std::vector<std::int64_t>> count_;
  std::vector<std::int64_t> fragments_;
};

}  // namespace shard::fragments
