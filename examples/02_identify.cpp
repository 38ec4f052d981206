// 02_identify: turning a demonstration into a plan (docs/topology.md#identification-contract,
// docs/planning.md). A "demonstration" here is a sequence of P-data (in the full system they come
// from camera frames); identification names the movement primitive behind each step. Shows the
// ambiguous case (a curl on a terminal segment is also a Cross move), an inverse step, a step seen
// from the other end, and writes one SVG Gauss diagram per step (identify_step_N.svg): the rope is
// the horizontal line from the start terminal (left) to the end terminal (right), each arc joins
// the two passages of a crossing (blue +, red −), a filled dot is the upper passage; the step's new
// passages are bold.
#include <fstream>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "kpo/topology.hpp"

namespace {

// The passages a forward move inserts, in the numbering of the state after it
// (docs/topology.md#moves).
std::set<int> new_passages(const kpo::move& m, int n_after) {
  if (const auto* r1 = std::get_if<kpo::r1_move>(&m)) return {r1->s, r1->s + 1};
  if (const auto* r2 = std::get_if<kpo::r2_move>(&m))
    return {r2->s, r2->s + 1, r2->u + 2, r2->u + 3};
  if (const auto* r3 = std::get_if<kpo::r3_move>(&m))
    return {r3->i - 1, r3->i, r3->j - 1, r3->j, r3->k - 1, r3->k};  // changed, not new
  if (const auto* cs = std::get_if<kpo::cs_move>(&m)) return {1, cs->s + 1};
  return {std::get<kpo::ce_move>(m).s, n_after};
}

void write_svg(const std::string& path, const kpo::pdata& p, const std::set<int>& bold,
               const std::string& title) {
  const int dx = 36, base = 150, n = p.size();
  const int width = dx * (n + 1) + 40;
  std::ofstream svg(path);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << width << "' height='190' "
      << "font-family='sans-serif' font-size='12'>\n"
      << "<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='10' y='18'>" << title << "</text>\n"
      << "<line x1='20' y1='" << base << "' x2='" << 20 + dx * (n + 1) << "' y2='" << base
      << "' stroke='black' stroke-width='2'/>\n";
  for (int x = 1; x <= n; ++x) {
    const int y = p.sigma(x);
    if (y < x) continue;
    const int x0 = 20 + dx * x, x1 = 20 + dx * y, r = (x1 - x0) / 2;
    const bool b = bold.count(x) || bold.count(y);
    svg << "<path d='M " << x0 << ' ' << base << " A " << r << ' ' << std::min(r, 120) << " 0 0 1 "
        << x1 << ' ' << base << "' fill='none' stroke='" << (p.sign(x) > 0 ? "#1f5fbf" : "#c0392b")
        << "' stroke-width='" << (b ? 3.5 : 1.5) << "'/>\n";
  }
  for (int x = 1; x <= n; ++x)
    svg << "<circle cx='" << 20 + dx * x << "' cy='" << base << "' r='5' stroke='black' fill='"
        << (p.is_upper(x) ? "black" : "white") << "'/>\n<text x='" << 16 + dx * x << "' y='"
        << base + 22 << "'>" << x << "</text>\n";
  svg << "<text x='8' y='" << base + 22 << "'>s</text><text x='" << 14 + dx * (n + 1) << "' y='"
      << base + 22 << "'>e</text>\n</svg>\n";
}

}  // namespace

int main() {
  // A demonstration: the end terminal crosses over segment 1, then the start terminal under
  // the new loop, then a curl is tied at the start.
  std::vector<kpo::pdata> states{kpo::pdata{}};
  for (const char* step : {"Ce s=1 terminal=over sign=+", "Cs s=2 terminal=under sign=+",
                           "Ce s=3 terminal=over sign=-", "R1 s=1 first=upper sign=-"})
    states.push_back(kpo::apply(states.back(), kpo::parse_move(step)));

  std::cout << "plan:\n";
  for (std::size_t t = 1; t < states.size(); ++t) {
    const auto moves = kpo::identify(states[t - 1], states[t]);
    // identify returns every explanation; a curl on a terminal segment is also a Cross move
    std::cout << "  step " << t << ':';
    for (const auto& m : moves) std::cout << "  [" << kpo::to_string(m) << ']';
    std::cout << '\n';
    if (moves.empty()) return 1;
    const kpo::move& m = moves.front().m;
    write_svg("identify_step_" + std::to_string(t) + ".svg", states[t],
              new_passages(m, states[t].size()),
              "step " + std::to_string(t) + ": " + kpo::to_string(m));
    // the production identification and the thesis' oracle agree
    if (moves != kpo::identify_reference(states[t - 1], states[t])) return 1;
  }

  // Crossings removed: the step is reported as the inverse of a forward move.
  for (const auto& m : kpo::identify(states[2], states[1]))
    std::cout << "undoing step 2: " << kpo::to_string(m) << '\n';

  // The camera may swap the ends: with either_end the step is also matched traced backwards.
  const kpo::pdata seen = states[3].reversed();
  std::cout << "step 3 with the ends swapped: " << kpo::identify(states[2], seen).size()
            << " answers; with either_end:";
  for (const auto& m : kpo::identify(states[2], seen, {.either_end = true}))
    std::cout << " [" << kpo::to_string(m) << ']';
  std::cout << '\n';

  // Equal states need no move: identify returns nothing, the caller sees before == after.
  std::cout << "identity gives " << kpo::identify(states[4], states[4]).size() << " moves\n";
  return 0;
}
