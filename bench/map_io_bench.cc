// The map checkpoint: one saveMap (encode, fsync'd temporary, .prev link, rename, .ot) and one
// loadMap, on the half-explored benchmark state of the core benchmarks (makeBenchmarkState: a
// 185,600-voxel box, integrated from frames of 32 or 64 px), in a folder under /tmp.

#include <unistd.h>

#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "core/synthetic.h"
#include "io/map_io.h"

namespace {

using namespace vantage;

const VoxelGrid& state(int image_px) {
  static const VoxelGrid g32 = makeBenchmarkState(MapOptions{}, CameraOptions{}, 32);
  static const VoxelGrid g64 = makeBenchmarkState(MapOptions{}, CameraOptions{}, 64);
  return image_px == 32 ? g32 : g64;
}

std::string folder() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / ("vantage_map_bench_" + std::to_string(::getpid()))).string();
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

void BM_SaveMap(benchmark::State& s) {
  const VoxelGrid& g = state(static_cast<int>(s.range(0)));
  const std::string stem = folder() + "/map" + std::to_string(s.range(0));
  for (auto _ : s) io::saveMap(g, stem);
  s.counters["vmap_bytes"] = static_cast<double>(std::filesystem::file_size(stem + ".vmap"));
  s.counters["voxels"] = static_cast<double>(g.size());
}
BENCHMARK(BM_SaveMap)->Arg(32)->Arg(64)->ArgName("image_px")->Unit(benchmark::kMillisecond);

void BM_LoadMap(benchmark::State& s) {
  const VoxelGrid& g = state(static_cast<int>(s.range(0)));
  const std::string stem = folder() + "/load" + std::to_string(s.range(0));
  io::saveMap(g, stem);
  for (auto _ : s) benchmark::DoNotOptimize(io::loadMap(stem));
}
BENCHMARK(BM_LoadMap)->Arg(32)->Arg(64)->ArgName("image_px")->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
