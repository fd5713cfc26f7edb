// SPDX-License-Identifier: MIT
// The Interpreter contract the GUI's console relies on beyond `formwork run` (tested by
// test_run.py): one interpreter runs several scripts, each in a fresh __main__ with its own
// sys.argv, and puts sys.argv, sys.path and __main__ back afterwards; a second interpreter
// while one is alive is refused.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "formwork/error.h"
#include "formwork/python_embed.h"

namespace formwork::python {
namespace {

namespace fs = std::filesystem;

class PythonEmbed : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("formwork_python_embed_test_" + std::to_string(::getpid()));
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string Write(const std::string& name, const std::string& text) {
    const fs::path path = folder_ / name;
    std::ofstream(path) << text;
    return path.string();
  }
  std::string Read(const std::string& name) {
    std::ifstream stream(folder_ / name);
    return std::string(std::istreambuf_iterator<char>(stream), {});
  }

  fs::path folder_;
};

TEST_F(PythonEmbed, RunsScriptsOneAfterAnotherAndRestoresTheInterpreter) {
  const std::string out = (folder_ / "out.txt").string();
  const std::string first = Write("first.py",
                                  "import sys\n"
                                  "leftover = 'from the first script'\n"
                                  "open(" + ("'" + out + "'") + ", 'w').write(repr(sys.argv[1:]) + '\\n')\n"
                                  "sys.exit(4)\n");
  const std::string second = Write("second.py",
                                   "import sys\n"
                                   "with open(" + ("'" + out + "'") + ", 'a') as f:\n"
                                   "    f.write(repr(sys.argv[1:]) + ' ' + str('leftover' in globals()) + ' ' + __name__ + '\\n')\n");
  const std::string check = Write("check.py",
                                  "import sys\n"
                                  "folder = " + ("'" + folder_.string() + "'") + "\n"
                                  "with open(" + ("'" + out + "'") + ", 'a') as f:\n"
                                  "    f.write(str(sys.path.count(folder)) + '\\n')\n");
  Interpreter interpreter;
  EXPECT_THROW(Interpreter second_one, Error);
  EXPECT_EQ(interpreter.RunFile(first, {"-a", "1"}), 4);
  EXPECT_EQ(interpreter.RunFile(second, {"--b"}), kScriptOk);
  // The script folder was put on sys.path once per run and taken off afterwards: during this
  // third run it is there exactly once.
  EXPECT_EQ(interpreter.RunFile(check, {}), kScriptOk);
  EXPECT_EQ(Read("out.txt"), "['-a', '1']\n['--b'] False __main__\n1\n");
  EXPECT_EQ(interpreter.RunFile((folder_ / "missing.py").string(), {}), kScriptUnreadable);
  EXPECT_EQ(interpreter.RunFile(Write("fails.py", "raise RuntimeError('x')\n"), {}), kScriptFailed);
  EXPECT_EQ(interpreter.RunFile(Write("interrupted.py", "raise KeyboardInterrupt\n"), {}), kScriptInterrupted);
}

}  // namespace
}  // namespace formwork::python
