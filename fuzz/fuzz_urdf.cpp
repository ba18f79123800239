// Fuzz target: a URDF is vetted before MuJoCo 2.2.2's reader sees it (body/src/urdf_check.cpp),
// because that reader crashes on some malformed files. Whatever URDF text comes in,
// load_mujoco_model gives a model or an error message, never a crash (inside MuJoCo included)
// or a hang. Inputs whose root element is not <robot> are left out: MJCF is MuJoCo's own format.
#include <cstdio>
#include <cstdlib>
#include <string>

#include <unistd.h>

#include <mujoco/mujoco.h>
#include <pugixml.hpp>

#include "fuzz_common.hpp"
#include "kme/body/model.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace kme;
  const auto text = fuzz::text_of(data, size);
  // only URDF
  pugi::xml_document doc;
  if (!doc.load_buffer(text.data(), text.size()) || !doc.child("robot")) return 0;

  // MuJoCo reads files: the input goes to a private temporary one, removed at once after
  char path[] = "/tmp/kme-fuzz-urdf-XXXXXX.urdf";
  const int fd = mkstemps(path, 5);
  if (fd < 0) return 0;
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::write(fd, data + written, size - written);
    if (n <= 0) break;
    written += static_cast<std::size_t>(n);
  }
  ::close(fd);
  std::string error;
  mjModel* m = body::load_mujoco_model(path, &error);
  ::unlink(path);
  fuzz::expect(m != nullptr || !error.empty(), "a model that does not load says why");
  if (m) mj_deleteModel(m);
  return 0;
}
