// Acceptance count of planning from observation (docs/planning.md): random demonstrations of 1
// to 6 steps (Cross moves of either terminal over and under, R1 curls, R2 tongues, idle frames)
// are rendered, planned from their frames through the vision pipeline, and compared with the
// generated plan: exactly the same moves per step, Cross parameters within ±0.05 (position),
// ±10° (argument) and ±0.03 (length).
//
//   example_31_planning_acceptance [COUNT [FIRST_SEED]]     (default: 10 demonstrations, seed 0)
//
// Prints every demonstration that is not planned exactly (and every seed the generator could not
// make a demonstration of), then the count; exits 1 below 98%.
// The full count (COUNT = 200) is recorded in docs/planning.md.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "kpo/planning/plan_from_frames.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/rope_renderer.hpp"
#include "kpo/testing/plan_check.hpp"

int main(int argc, char** argv) {
  const int count = argc > 1 ? std::atoi(argv[1]) : 10;
  const auto first = static_cast<std::uint32_t>(argc > 2 ? std::atoi(argv[2]) : 0);
  if (count <= 0) {
    std::cerr << "usage: example_31_planning_acceptance [COUNT [FIRST_SEED]]\n";
    return 2;
  }
  const kpo::demonstration_options o;
  kpo::render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  const kpo::rope_renderer renderer(o.cam, rc);
  int exact = 0, steps = 0, frames = 0, skipped = 0;
  std::vector<double> errors[3];  // |Δ| of position, argument (°), length per planned Cross step
  // The argument measured by the chain fits instead of the direction chain (for the record,
  // docs/planning.md): the curvature-following window, and the fixed one.
  std::vector<double> fit_errors[2];
  int kinds[4] = {0, 0, 0, 0};
  const auto t0 = std::chrono::steady_clock::now();
  std::uint32_t seed = first;
  for (int i = 0; i < count; ++seed) {
    const int n = 1 + static_cast<int>(seed % 6);
    // The generator gives up when it finds no room on the table for n steps of this rope
    // (it happens for some 6-step seeds): such a seed is skipped, counted, and replaced by the
    // next one, so that COUNT demonstrations are planned.
    const std::optional<kpo::demonstration> found = kpo::try_random_demonstration(n, o, seed);
    if (!found) {
      std::cout << "seed " << seed << " skipped: no demonstration of " << n
                << " steps fits the table\n";
      ++skipped;
      continue;
    }
    const kpo::demonstration& d = *found;
    ++i;
    for (const auto& s : d.steps) ++kinds[static_cast<int>(s.kind)];
    const auto rendered = kpo::render_demonstration(d, renderer, 100 * seed);
    std::vector<kpo::frame_view> views;
    for (const auto& f : rendered) views.push_back(f.view());
    steps += n;
    frames += static_cast<int>(views.size());
    kpo::planning_options po;
    po.vision.start = d.states.front().k.points.front().table;
    std::string why;
    try {
      const auto r = kpo::plan_from_frames(views, o.cam, po);
      if (r.ok()) {
        why = kpo::plan_mismatch(r.plan, d).value_or("");
        if (why.empty()) {  // the parameters' errors, for the record (docs/planning.md)
          std::size_t k = 0;
          for (const auto& st : d.steps) {
            if (st.kind == kpo::demo_step_kind::idle) continue;
            const auto& got = r.plan.steps[k++];
            if (!st.cross || !got.cross) continue;
            errors[0].push_back(std::abs(got.cross->position - st.cross->position));
            errors[1].push_back(kpo::argument_error(got.cross->argument, st.cross->argument));
            errors[2].push_back(std::abs(got.cross->length - st.cross->length));
            kpo::object_parameter_options fo;
            fo.direction_chain = false;
            for (int v = 0; v < 2; ++v) {
              if (v == 1) fo.direction_max_turn = 1e9;
              const auto& kb = r.plan.states[k - 1].k;
              const auto& ka = r.plan.states[k].k;
              const auto alt =
                  kpo::cross_object_parameters(kb, ka, got.cross->terminal, got.cross->segment, fo);
              fit_errors[v].push_back(kpo::argument_error(alt.argument, st.cross->argument));
            }
          }
        }
      } else
        why = "step " + std::to_string(r.unexplained->step + 1) + " unexplained";
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (why.empty())
      ++exact;
    else
      std::cout << "seed " << seed << " (" << n << " steps): " << why << '\n';
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double pct = 100.0 * exact / count;
  std::cout << exact << " / " << count << " demonstrations planned exactly (" << pct << " %); "
            << steps << " steps (" << kinds[0] << " Cross, " << kinds[1] << " R1, " << kinds[2]
            << " R2) and " << kinds[3] << " idle frames in " << frames << " frames, " << s << " s; "
            << skipped << " seeds skipped (not generated)\n";
  const char* names[3] = {"position", "argument", "length"};
  std::cout << "Cross parameter errors over " << errors[0].size()
            << " steps (median / 99th pct. / max):";
  for (int k = 0; k < 3; ++k) {
    auto& e = errors[k];
    if (e.empty()) break;
    std::sort(e.begin(), e.end());
    std::cout << (k ? "," : "") << ' ' << names[k] << ' ' << e[e.size() / 2] << " / "
              << e[e.size() * 99 / 100] << " / " << e.back();
  }
  for (int v = 0; v < 2; ++v) {
    auto& e = fit_errors[v];
    if (e.empty()) break;
    std::sort(e.begin(), e.end());
    std::cout << "\nargument by the chain fit (" << (v ? "fixed" : "curvature-following")
              << " window): " << e[e.size() / 2] << " / " << e[e.size() * 99 / 100] << " / "
              << e.back();
  }
  std::cout << '\n';
  return pct >= 98.0 ? 0 : 1;
}
