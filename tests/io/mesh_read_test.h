#pragma once
// The fixture of the mesh reader tests (mesh_io_test.cc, gltf_reader_test.cc): a fresh directory
// per test and the InputError message of reading a mesh.

#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "io/mesh_io.h"
#include "input_error_test.h"
#include "temp_dir_test.h"

namespace vantage::test_support {

class MeshReadTest : public TempDirTest {
 protected:
  // readMesh's InputError message for `path`, or "no error".
  static std::string errorOf(const std::string& path) {
    return inputErrorOf([&] { io::readMesh(path); });
  }
  // Writes `text` with its first `from` replaced by `to` as `name`; a failure when `from` is absent.
  std::string writeEdited(const std::string& name, std::string text, const std::string& from,
                          const std::string& to) const {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return write(name, text);
  }
};

}  // namespace vantage::test_support
