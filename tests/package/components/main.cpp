// Consumer of the installed package's png and json components: a P-data through its JSON form
// and a small 16-bit height image through PNG, both round trips exact.
#include <kpo/io/json.hpp>
#include <kpo/io/png.hpp>
#include <kpo/topology.hpp>

#include <cstdint>
#include <iostream>

int main() {
  const kpo::pdata p = kpo::pdata::parse("1 2 3 4 5 6\n4 5 6 1 2 3\n3 1 2 4 2 1\n");
  const nlohmann::json j = p;
  const bool json_ok = kpo::pdata_from_json(nlohmann::json::parse(j.dump())) == p;

  kpo::image_u16 height(5, 3);
  for (int y = 0; y < height.height(); ++y)
    for (int x = 0; x < height.width(); ++x)
      height(x, y) = static_cast<std::uint16_t>(1000 * y + 37 * x);
  const kpo::image_u16 back = kpo::decode_png_u16(kpo::encode_png(height));
  const bool png_ok = back == height;

  std::cout << j.dump() << '\n'
            << (png_ok ? "png round trip exact" : "png round trip FAILED") << '\n';
  return json_ok && png_ok ? 0 : 1;
}
