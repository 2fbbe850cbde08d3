// Helpers of the MPI tests that start the real tools under mpirun and compare their files
// bit for bit (tests/mpi/*_ranks.cpp).
#pragma once

#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <array>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/model_io.hpp"

namespace shard::mpitest {

namespace fs = std::filesystem;

inline const fs::path tools = fs::path(SHARD_BINARY_DIR) / "tools";

inline fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("shard-test-mpi-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Runs a shell command with its output in the scratch file `log`; returns the exit code.
inline int run(const std::string& command, const std::string& log = "log.txt") {
  int status = std::system((command + " > " + scratch(log).string() + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

inline std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline std::string mpirun(int ranks) {
  return std::string(SHARD_MPIEXEC) + " --oversubscribe -np " + std::to_string(ranks) + " ";
}

// The first line of a log that reports the instability (rank 0 reports it), without the
// file name of the last good state; empty if there is none.
inline std::string instability_line(const std::string& log) {
  auto at = log.find("numerical instability at step");
  if (at == std::string::npos) return {};
  auto end = log.find_first_of(";\n", at);
  return log.substr(at, end == std::string::npos ? std::string::npos : end - at);
}

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The datasets of type T named in `paths` hold the same bits in both files.
template <class T>
void expect_same_datasets(const h5::File& a, const h5::File& b, const std::vector<std::string>& paths) {
  for (const auto& d : paths) EXPECT_TRUE(same_bits(a.read<T>(d), b.read<T>(d))) << d;
}

// Step (where the file has one), /history (every column and the momentum) and every tracer
// are the same bits.
inline void expect_same_history(const h5::File& a, const h5::File& b) {
  if (a.has_attr("/", "step")) {
    EXPECT_EQ(a.attr_int("/", "step"), b.attr_int("/", "step"));
  }
  EXPECT_TRUE(same_bits(a.read<Vec3>("/history/momentum"), b.read<Vec3>("/history/momentum")));
  // What set each step, counted over the run (restarts continue the counts).
  EXPECT_EQ(a.attr_strings("/run", "dt_bound_labels"), b.attr_strings("/run", "dt_bound_labels"));
  EXPECT_EQ(a.attr_doubles("/run", "dt_bound_steps"), b.attr_doubles("/run", "dt_bound_steps"));
  for (const auto& c : a.attr_strings("/history", "columns"))
    EXPECT_TRUE(same_bits(a.read<double>("/history/" + c), b.read<double>("/history/" + c))) << "/history/" << c;
  for (const auto& t : a.children("/tracers")) {
    std::string g = "/tracers/" + t;
    expect_same_datasets<double>(a, b, {g + "/time"});
    expect_same_datasets<Vec3>(a, b, {g + "/position", g + "/velocity"});
  }
}

// The mesh state (nodes, element state) and /history of two files are the same bits.
inline void expect_same_mesh(const fs::path& a_path, const fs::path& b_path) {
  auto a = io::open_shard_file(a_path);
  auto b = io::open_shard_file(b_path);
  expect_same_datasets<Vec3>(a, b, {"/mesh/node_position", "/mesh/node_velocity"});
  expect_same_datasets<double>(a, b, {"/mesh/plastic_strain", "/mesh/internal_energy"});
  expect_same_datasets<std::array<double, 6>>(a, b, {"/mesh/stress"});
  expect_same_datasets<std::uint8_t>(a, b, {"/mesh/eroded"});
  expect_same_history(a, b);
}

// The three runs of a case of `tool`: one rank with a checkpoint every `checkpoint_every`,
// two ranks, two ranks from the one-rank checkpoint; returns the three outputs.
inline std::array<fs::path, 3> run_on_one_and_two_ranks(const std::string& tool, const std::string& name,
                                                        const std::string& arguments,
                                                        const std::string& checkpoint_every) {
  auto one = scratch(name + "1.h5"), two = scratch(name + "2.h5"), again = scratch(name + "-restart2.h5");
  auto command = (tools / tool).string() + " --quiet " + arguments;
  EXPECT_EQ(run(mpirun(1) + command + " -o " + one.string() + " --checkpoint-every '" + checkpoint_every + "'", name + "1.txt"), 0)
      << read_text(scratch(name + "1.txt"));
  EXPECT_EQ(run(mpirun(2) + command + " -o " + two.string(), name + "2.txt"), 0) << read_text(scratch(name + "2.txt"));
  auto checkpoint = scratch(name + "1.checkpoint.h5");
  EXPECT_TRUE(fs::exists(checkpoint));
  EXPECT_EQ(run(mpirun(2) + command + " --restart " + checkpoint.string() + " -o " + again.string(), name + "3.txt"), 0)
      << read_text(scratch(name + "3.txt"));
  return {one, two, again};
}

// The model file `source` changed by `change` (a case a scene refuses, such as dt_safety
// above 1), written to `path`.
template <class Change>
void write_changed_model(const fs::path& source, const fs::path& path, Change change) {
  Model m = io::read_model(io::open_shard_file(source));
  change(m);
  auto f = h5::File::create(path);
  io::write_header(f, {"model", "mpi test", {source}}, m.scene_text);
  io::write_model(f, m);
}

// What one run of an unstable model left: its log, the instability line of it, and the last
// good state it wrote.
struct UnstableRun {
  std::string log, message;
  fs::path last_good;
};

// `tool` on the unstable `model` on one and on two ranks: each must exit with 3, write no
// output, leave a last good state and report the instability.
inline std::array<UnstableRun, 2> run_unstable_on_one_and_two_ranks(const std::string& tool, const fs::path& model,
                                                                    const std::string& name) {
  std::array<UnstableRun, 2> runs;
  for (int ranks : {1, 2}) {
    auto out = scratch(name + std::to_string(ranks) + ".h5");
    auto log = name + std::to_string(ranks) + ".txt";
    UnstableRun& r = runs[static_cast<std::size_t>(ranks - 1)];
    EXPECT_EQ(run(mpirun(ranks) + (tools / tool).string() + " " + model.string() + " -o " + out.string(), log), 3)
        << read_text(scratch(log));
    EXPECT_FALSE(fs::exists(out));
    r.log = read_text(scratch(log));
    r.message = instability_line(r.log);
    r.last_good = scratch(name + std::to_string(ranks) + ".last-good.h5");
    EXPECT_TRUE(fs::exists(r.last_good)) << r.log;
    EXPECT_FALSE(r.message.empty()) << r.log;
  }
  return runs;
}

}  // namespace shard::mpitest
