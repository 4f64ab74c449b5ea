// The bad-input corpus (tests/bad-inputs): every case exits 2 with one line on stderr that
// names the file and the problem, and creates or damages no output.
#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.h"

namespace plc {
namespace {

namespace fs = std::filesystem;

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

std::string substitute(std::string s, const std::string& key, const std::string& value) {
  for (size_t pos; (pos = s.find(key)) != std::string::npos;) s.replace(pos, key.size(), value);
  return s;
}

TEST(BadInputs, EveryCaseFailsCleanly) {
  fs::path corpus = test::sourcePath("tests/bad-inputs");
  int cases = 0;
  std::vector<fs::path> dirs;
  for (const auto& entry : fs::directory_iterator(corpus))
    if (entry.is_directory()) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  for (const fs::path& dir : dirs) {
    SCOPED_TRACE(dir.filename().string());
    test::TempDir out;
    std::string expect = trimmed(test::readFile((dir / "expect.txt").string()));
    std::string extra = fs::exists(dir / "args.txt") ? trimmed(test::readFile((dir / "args.txt").string())) : "";
    extra = substitute(substitute(extra, "{dir}", dir.string()), "{out}", out.path().string());
    test::writeFile(out.file("keep.exr"), "precious bytes");
    // scene.json, or a Mitsuba scene.xml, or a glTF scene.gltf
    std::string scene = (dir / "scene.json").string();
    for (const char* other : {"scene.xml", "scene.gltf"})
      if (fs::exists(dir / other)) scene = (dir / other).string();
    for (const std::string& output : {out.file("new.exr"), out.file("keep.exr")}) {
      auto r = test::runPlc("render " + scene + " -q -o " + output + " " + extra);
      EXPECT_EQ(r.exitCode, 2) << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(expect), std::string::npos) << "expected '" << expect << "' in: " << r.err;
      // The offending file lives in the case folder, so its path names the case.
      EXPECT_NE(r.err.find(dir.string()), std::string::npos) << r.err;
    }
    EXPECT_FALSE(fs::exists(out.file("new.exr")));
    EXPECT_EQ(test::readFile(out.file("keep.exr")), "precious bytes");
    for (const auto& e : fs::directory_iterator(out.path()))
      EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << "temporary left behind: " << e.path();
    ++cases;
  }
  RecordProperty("cases", cases);
  EXPECT_GE(cases, 30);
}

}  // namespace
}  // namespace plc
