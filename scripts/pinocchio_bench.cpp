// The Pinocchio anchor of benches/trees.rs: ns per call of pinocchio::crba, nonLinearEffects and
// aba on one model, built with -O3 -march=native against the headers of the `pin` wheel
// (scripts/bench_vs_pinocchio.sh compiles and runs it; docs/performance.md, "Trees against
// Pinocchio").
//
// The model is read from a Pinocchio text archive that the wheel's own URDF parser wrote
// (scripts/pinocchio_model.py: buildModelFromUrdf, fixed base, gravity (0, 0, -9.80665)). The
// algorithms are header templates instantiated in this translation unit with this machine's
// instruction set; loading the archive here as well keeps every Eigen type in one layout (the
// prebuilt parser library is compiled for baseline x86-64, whose alignment differs from
// -march=native's, so its Model cannot be handed to code built with -march=native).
//
// Usage: pinocchio_bench MODEL.txt [--seconds S]
// Prints one JSON object: {"nv": .., "crba_local": ns, "crba_world": ns, "nle": ns,
// "aba_local": ns, "aba_world": ns} (median over batches of the time per call).

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/joint-configuration.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>
#include <pinocchio/serialization.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <random>
#include <string>
#include <vector>

namespace {

volatile double sink = 0.0;

// Median over batches of the wall time per call of `f`, in ns. Each batch runs `per_batch`
// calls; batches repeat until `seconds` have passed (at least 31 batches).
template <typename F>
double median_ns(F &&f, double seconds) {
  using clock = std::chrono::steady_clock;
  // Warm up and size the batch to about 50 µs.
  long per_batch = 1;
  for (;;) {
    auto t0 = clock::now();
    for (long i = 0; i < per_batch; ++i) f();
    double dt = std::chrono::duration<double>(clock::now() - t0).count();
    if (dt > 5e-5) break;
    per_batch *= 2;
  }
  std::vector<double> per_call;
  auto start = clock::now();
  while (per_call.size() < 31 ||
         std::chrono::duration<double>(clock::now() - start).count() < seconds) {
    auto t0 = clock::now();
    for (long i = 0; i < per_batch; ++i) f();
    double dt = std::chrono::duration<double>(clock::now() - t0).count();
    per_call.push_back(dt * 1e9 / static_cast<double>(per_batch));
  }
  std::nth_element(per_call.begin(), per_call.begin() + per_call.size() / 2, per_call.end());
  return per_call[per_call.size() / 2];
}

}  // namespace

int main(int argc, char **argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s MODEL.txt [--seconds S]\n", argv[0]);
    return 2;
  }
  double seconds = 1.0;
  for (int i = 2; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else {
      std::fprintf(stderr, "unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  pinocchio::Model model;
  try {
    model.loadFromText(argv[1]);
  } catch (const std::exception &e) {
    std::fprintf(stderr, "cannot load %s: %s\n", argv[1], e.what());
    return 1;
  }
  pinocchio::Data data(model);

  // One random state (seeded): q near the neutral configuration, q̇ and τ in [-1, 1].
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd dq(model.nv), v(model.nv), tau(model.nv);
  for (int k = 0; k < model.nv; ++k) {
    dq[k] = u(rng);
    v[k] = u(rng);
    tau[k] = u(rng);
  }
  Eigen::VectorXd q = pinocchio::integrate(model, pinocchio::neutral(model), dq);

  using pinocchio::Convention;
  double crba_local = median_ns(
      [&] { sink = sink + pinocchio::crba(model, data, q, Convention::LOCAL)(0, 0); }, seconds);
  double crba_world = median_ns(
      [&] { sink = sink + pinocchio::crba(model, data, q, Convention::WORLD)(0, 0); }, seconds);
  double nle = median_ns(
      [&] { sink = sink + pinocchio::nonLinearEffects(model, data, q, v)[0]; }, seconds);
  double aba_local = median_ns(
      [&] { sink = sink + pinocchio::aba(model, data, q, v, tau, Convention::LOCAL)[0]; },
      seconds);
  double aba_world = median_ns(
      [&] { sink = sink + pinocchio::aba(model, data, q, v, tau, Convention::WORLD)[0]; },
      seconds);

  std::printf(
      "{\"nv\": %d, \"crba_local\": %.1f, \"crba_world\": %.1f, \"nle\": %.1f, "
      "\"aba_local\": %.1f, \"aba_world\": %.1f}\n",
      model.nv, crba_local, crba_world, nle, aba_local, aba_world);
  return 0;
}
