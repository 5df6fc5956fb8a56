// Draws a made-up photo (a sunset: a gradient sky and a dark disc) in pencil and writes it as a binary PPM:
//   pastel_consumer [OUTPUT.ppm]
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <pastel/pastel.hpp>

int main(int argc, char** argv) {
  const int width = 160, height = 120;
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const bool disc = std::hypot(x - 100.0, y - 70.0) < 30.0;
      unsigned char* pixel = &rgb[(static_cast<std::size_t>(y) * width + x) * 3];
      pixel[0] = disc ? 40 : static_cast<unsigned char>(250 - y);
      pixel[1] = disc ? 30 : static_cast<unsigned char>(120 + y);
      pixel[2] = disc ? 60 : static_cast<unsigned char>(80 + x / 2);
    }
  }
  try {
    pastel::Renderer renderer;
    pastel::Options options;
    options.style = "pencil";
    options.settings["outline"] = "0.8";
    const pastel::ImageView photo{rgb.data(), width, height, 3, pastel::SampleType::UInt8, 0};
    const pastel::Image drawing = renderer.render(photo, options);
    std::cout << "pastel " << pastel::version() << " drew " << drawing.width << "x" << drawing.height << " on "
              << renderer.device_name() << "\n";
    if (argc > 1) {
      std::ofstream out(argv[1], std::ios::binary);
      out << "P6\n" << drawing.width << " " << drawing.height << "\n255\n";
      out.write(reinterpret_cast<const char*>(drawing.bytes.data()),
                static_cast<std::streamsize>(drawing.bytes.size()));
    }
  } catch (const pastel::Error& error) {
    std::cerr << "pastel_consumer: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
