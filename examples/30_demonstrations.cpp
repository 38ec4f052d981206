// The bundled demonstrations (thesis §5.3, Fig. 5.2): knots tied by Cross moves of the end
// terminal, rendered as RGB + height frames with the camera file `kpo plan` needs.
//
//   example_30_demonstrations [NAME...]     NAME: overhand, figure-eight, tucked-overhand,
//                                           cinquefoil, stevedore, all
//
// writes camera.json and NAME_I_rgb.png / NAME_I_height.png (state I = 0, 1, …) into the
// current directory — by default the overhand only (the frames are large, 1600 × 1200) — and
// prints each demonstration's ground truth: the moves of every step and the Cross moves'
// object-level parameters, and the knot the last state's over-closure is. Then, for instance:
//
//   kpo plan --camera camera.json overhand_0_rgb.png:overhand_0_height.png ... --svg plan.svg
#include <iostream>
#include <set>
#include <string>

#include "kpo/io/json.hpp"
#include "kpo/io/png.hpp"
#include "kpo/planning/plan.hpp"
#include "kpo/sim/demonstration.hpp"
#include "kpo/sim/knot_demonstrations.hpp"
#include "kpo/sim/rope_renderer.hpp"

int main(int argc, char** argv) {
  std::set<std::string> wanted;
  for (int i = 1; i < argc; ++i) wanted.insert(argv[i]);
  if (wanted.empty()) wanted.insert("overhand");
  const kpo::demonstration_options o = kpo::bundled_demonstration_options();
  kpo::render_config rc;
  rc.width = o.width;
  rc.height = o.height;
  const kpo::rope_renderer renderer(o.cam, rc);
  kpo::write_camera("camera.json", o.cam);
  for (const kpo::bundled_demonstration& b : kpo::bundled_demonstrations()) {
    if (!wanted.count("all") && !wanted.count(b.name)) continue;
    std::cout << b.name << " (" << b.demo.steps.size() << " Cross moves, over-closure " << b.knot
              << ")\n";
    for (std::size_t i = 0; i < b.demo.steps.size(); ++i) {
      const kpo::demonstration_step& s = b.demo.steps[i];
      std::cout << "  step " << i + 1 << ":";
      for (const auto& m : s.moves) std::cout << " [" << kpo::to_string(m) << "]";
      std::cout << "\n    " << kpo::to_string(*s.cross) << '\n';
    }
    const auto frames = kpo::render_demonstration(b.demo, renderer, 7);
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const std::string stem = b.name + "_" + std::to_string(i);
      kpo::write_frame(frames[i].view(), stem + "_rgb.png", stem + "_height.png");
    }
    const auto k = kpo::over_closure_knot(b.demo.states.back().p);
    if (!k || k->name != b.knot) {
      std::cerr << b.name << ": the last state's over-closure is not " << b.knot << '\n';
      return 1;
    }
  }
  return 0;
}
