// The public C++ interface timed on one photo: a render to compile (not counted), then REPETITIONS renders,
// each one's milliseconds on a line. The baseline bench/python_overhead.py holds the Python package to.
//   pastel_api_render PHOTO.ppm STYLE REPETITIONS
#include <chrono>
#include <fstream>
#include <iostream>
#include <pastel/pastel.hpp>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 4) {
    std::cerr << "usage: pastel_api_render PHOTO.ppm STYLE REPETITIONS\n";
    return 2;
  }
  std::ifstream in(argv[1], std::ios::binary);
  std::string magic;
  int width = 0, height = 0, maximum = 0;
  in >> magic >> width >> height >> maximum;
  in.get();
  if (magic != "P6" || maximum != 255 || width <= 0 || height <= 0) {
    std::cerr << "pastel_api_render: " << argv[1] << " is not an 8-bit binary PPM\n";
    return 1;
  }
  std::vector<unsigned char> rgb(static_cast<std::size_t>(width) * height * 3);
  in.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  try {
    pastel::Renderer renderer;
    pastel::Options options;
    options.style = argv[2];
    const pastel::ImageView photo{rgb.data(), width, height, 3, pastel::SampleType::UInt8, 0};
    renderer.render(photo, options);
    for (int i = 0, n = std::stoi(argv[3]); i < n; ++i) {
      const auto start = std::chrono::steady_clock::now();
      const pastel::Image drawing = renderer.render(photo, options);
      std::cout << std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count() << "\n";
    }
  } catch (const pastel::Error& error) {
    std::cerr << "pastel_api_render: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
