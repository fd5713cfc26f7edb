// SPDX-License-Identifier: MIT
// The Python console dock (gui/python_console.h) on the GUI's embedded interpreter: lines typed
// and run, multi-line blocks, tracebacks and the exits a script may try, completion, history,
// echoed GUI commands, and formwork.gui on a real main window. Runs under Xvfb; writes a
// screenshot of the dock that a separate test checks is not blank.
#include <string>

#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QFileInfo>
#include <QLineEdit>
#include <QMainWindow>
#include <QPlainTextEdit>
#include <QSaveFile>
#include <QSurfaceFormat>
#include <QTemporaryDir>
#include <QTest>
#include <QTextBlock>
#include <QTextCursor>
#include <QVTKOpenGLNativeWidget.h>

#include "formwork/generators.h"
#include "formwork/mesh_io.h"
#include "python_console.h"
#include "python_console_echo.h"
#include "python_console_module.h"

namespace formwork_gui {
namespace {

// Lines after the console's banner and start-up: what the test's own input produced.
class ConsoleTest : public ::testing::Test {
 protected:
  void SetUp() override {
    console_ = std::make_unique<PythonConsole>(ScriptingInterpreter());
    start_ = console_->Transcript().size();
  }
  QString Output() const { return console_->Transcript().mid(start_); }
  // Types `line` into the input and presses Enter, as a user would.
  void Type(const QString& line) {
    QTest::keyClicks(console_->input(), line);
    QTest::keyClick(console_->input(), Qt::Key_Return);
  }
  // The colour of the transcript text where `needle` starts (last occurrence).
  QColor ColourOf(const QString& needle) const {
    const QString text = console_->Transcript();
    const int at = text.lastIndexOf(needle);
    if (at < 0) return {};
    QTextCursor cursor(console_->transcript_view()->document());
    cursor.setPosition(at + 1);
    return cursor.charFormat().foreground().color();
  }

  std::unique_ptr<PythonConsole> console_;
  int start_ = 0;
};

TEST_F(ConsoleTest, StartsWithFormworkImportedAndNoErrors) {
  const QString banner = console_->Transcript();
  EXPECT_EQ(banner.indexOf("Traceback"), -1) << banner.toStdString();
  EXPECT_EQ(console_->prompt(), ">>> ");
  console_->RunLine("print(formwork.__name__, formwork.gui.__name__)");
  EXPECT_EQ(Output(), ">>> print(formwork.__name__, formwork.gui.__name__)\nformwork formwork.gui\n");
}

TEST_F(ConsoleTest, TypedLineShowsItsOutput) {
  Type("print(6 * 7)");
  EXPECT_EQ(Output(), ">>> print(6 * 7)\n42\n");
  EXPECT_TRUE(console_->input()->text().isEmpty());
  EXPECT_EQ(ColourOf("42"), PythonConsole::StdoutColour());
  // An expression's value is shown (repr), as in Python's console.
  Type("'a' + 'b'");
  EXPECT_TRUE(Output().endsWith(">>> 'a' + 'b'\n'ab'\n")) << Output().toStdString();
  // Output without a newline arrives as written.
  Type("import sys; sys.stdout.write('no newline')");
  EXPECT_TRUE(Output().contains("no newline")) << Output().toStdString();
}

TEST_F(ConsoleTest, MultiLineBlockRunsWhenComplete) {
  EXPECT_TRUE(console_->RunLine("def f():"));
  EXPECT_EQ(console_->prompt(), "... ");
  EXPECT_TRUE(console_->RunLine("    return 2"));
  EXPECT_EQ(console_->prompt(), "... ");
  EXPECT_FALSE(console_->RunLine(""));
  EXPECT_EQ(console_->prompt(), ">>> ");
  EXPECT_FALSE(console_->RunLine("f()"));
  EXPECT_EQ(Output(), ">>> def f():\n...     return 2\n... \n>>> f()\n2\n");
}

TEST_F(ConsoleTest, TracebackShownInErrorColourAndTheConsoleGoesOn) {
  console_->RunLine("1 / 0");
  const QString out = Output();
  EXPECT_TRUE(out.contains("Traceback (most recent call last):")) << out.toStdString();
  EXPECT_TRUE(out.contains("ZeroDivisionError: division by zero")) << out.toStdString();
  EXPECT_EQ(ColourOf("ZeroDivisionError"), PythonConsole::StderrColour());
  // A syntax error ends the block too.
  EXPECT_FALSE(console_->RunLine("def (:"));
  EXPECT_TRUE(Output().contains("SyntaxError")) << Output().toStdString();
  console_->RunLine("print('still here')");
  EXPECT_TRUE(Output().endsWith("still here\n"));
}

TEST_F(ConsoleTest, ExitsAndInterruptsNeverEndTheApplication) {
  for (const char* line : {"raise SystemExit(3)", "exit()", "quit()", "import sys; sys.exit('bye')",
                           "raise KeyboardInterrupt"}) {
    SCOPED_TRACE(line);
    const int before = console_->Transcript().size();
    EXPECT_FALSE(console_->RunLine(line));
    const QString out = console_->Transcript().mid(before);
    EXPECT_TRUE(out.contains("SystemExit") || out.contains("KeyboardInterrupt")) << out.toStdString();
    EXPECT_EQ(console_->prompt(), ">>> ");
  }
  // A block interrupted halfway (Ctrl+C at the "..." prompt) is dropped.
  console_->RunLine("for i in range(3):");
  ASSERT_EQ(console_->prompt(), "... ");
  QTest::keyClick(console_->input(), Qt::Key_C, Qt::ControlModifier);
  EXPECT_EQ(console_->prompt(), ">>> ");
  console_->RunLine("print('alive', 1 + 1)");
  EXPECT_TRUE(Output().endsWith("alive 2\n")) << Output().toStdString();
}

TEST_F(ConsoleTest, ClosedOrReplacedStreamsAffectOnlyTheirLine) {
  // Closing sys.stdout makes the rest of that line fail (shown as a traceback on stderr) ...
  console_->RunLine("import sys; sys.stdout.close(); print('lost')");
  EXPECT_TRUE(Output().contains("ValueError: I/O operation on closed file")) << Output().toStdString();
  EXPECT_FALSE(Output().contains("\nlost\n"));
  // ... and the next line has working streams again; so after replacing them with None.
  console_->RunLine("sys.stderr.close(); sys.stdout = None; sys.stderr = None");
  console_->RunLine("print('back'); 1 / 0");
  EXPECT_TRUE(Output().contains("back\n")) << Output().toStdString();
  EXPECT_TRUE(Output().contains("ZeroDivisionError")) << Output().toStdString();
  // input() has nothing to read instead of blocking the event loop.
  console_->RunLine("input('name? ')");
  EXPECT_TRUE(Output().contains("EOFError")) << Output().toStdString();
}

TEST_F(ConsoleTest, CompletesFormworkNames) {
  const QStringList words = console_->Complete("formwork.ma");
  EXPECT_TRUE(words.contains("formwork.make_energy(")) << words.join(" ").toStdString();
  EXPECT_TRUE(words.contains("formwork.make_panel_type(")) << words.join(" ").toStdString();
  for (const QString& word : words) EXPECT_TRUE(word.startsWith("formwork.ma")) << word.toStdString();
  // Tab in the input: several candidates list themselves; a unique one is filled in.
  QTest::keyClicks(console_->input(), "x = formwork.ma");
  QTest::keyClick(console_->input(), Qt::Key_Tab);
  EXPECT_TRUE(Output().contains("formwork.make_energy(")) << Output().toStdString();
  console_->input()->clear();
  QTest::keyClicks(console_->input(), "x = formwork.make_pan");
  QTest::keyClick(console_->input(), Qt::Key_Tab);
  EXPECT_EQ(console_->input()->text(), "x = formwork.make_panel_type(");
  console_->input()->clear();
  // Names defined in the console complete too.
  console_->RunLine("unusual_name_42 = 1");
  EXPECT_EQ(console_->Complete("unusual_na"), QStringList{"unusual_name_42"});
}

TEST_F(ConsoleTest, CompletionSurvivesObjectsThatRaise) {
  console_->RunLine("class Hostile:");
  console_->RunLine("    def __dir__(self): raise RuntimeError('no dir')");
  console_->RunLine("    def __getattr__(self, name): raise RuntimeError('no ' + name)");
  console_->RunLine("");
  console_->RunLine("h = Hostile()");
  const int before = console_->Transcript().size();
  EXPECT_NO_THROW(console_->Complete("h."));
  EXPECT_NO_THROW(console_->Complete("h.x.y"));
  EXPECT_NO_THROW(console_->Complete("undefined_name.attr"));
  EXPECT_TRUE(console_->Complete("").isEmpty());
  // Completion never prints tracebacks into the session.
  EXPECT_EQ(console_->Transcript().mid(before), QString());
  console_->RunLine("print('ok')");
  EXPECT_TRUE(Output().endsWith("ok\n"));
}

TEST_F(ConsoleTest, HistoryWalksWithUpAndDown) {
  console_->RunLine("a = 1");
  console_->RunLine("b = 2");
  QLineEdit* input = console_->input();
  QTest::keyClicks(input, "half typed");
  QTest::keyClick(input, Qt::Key_Up);
  EXPECT_EQ(input->text(), "b = 2");
  QTest::keyClick(input, Qt::Key_Up);
  EXPECT_EQ(input->text(), "a = 1");
  QTest::keyClick(input, Qt::Key_Down);
  EXPECT_EQ(input->text(), "b = 2");
  QTest::keyClick(input, Qt::Key_Down);
  EXPECT_EQ(input->text(), "half typed");
  // Recalling and running a line runs it again.
  input->clear();
  QTest::keyClick(input, Qt::Key_Up);
  QTest::keyClick(input, Qt::Key_Return);
  console_->RunLine("print(a + b)");
  EXPECT_TRUE(Output().endsWith("3\n"));
}

TEST_F(ConsoleTest, EchoedCommandsJoinTheHistoryWithoutRunning) {
  EchoCommand("echoed_value = 5");
  EXPECT_TRUE(Output().contains("# echoed_value = 5\n")) << Output().toStdString();
  EXPECT_EQ(console_->history().last(), "echoed_value = 5");
  EXPECT_EQ(ColourOf("echoed_value"), PythonConsole::EchoColour());
  console_->RunLine("print('echoed_value' in dir())");
  EXPECT_TRUE(Output().endsWith("False\n")) << Output().toStdString();
  // Up recalls it; Enter runs it.
  QTest::keyClick(console_->input(), Qt::Key_Up);
  QTest::keyClick(console_->input(), Qt::Key_Up);
  EXPECT_EQ(console_->input()->text(), "echoed_value = 5");
  QTest::keyClick(console_->input(), Qt::Key_Return);
  console_->RunLine("print(echoed_value)");
  EXPECT_TRUE(Output().endsWith("5\n"));
}

TEST(ConsoleEcho, LinesEchoedBeforeTheConsoleExistsReachIt) {
  EchoCommand("formwork.read_mesh('early.off')");
  PythonConsole console(ScriptingInterpreter());
  EXPECT_TRUE(console.Transcript().contains("# formwork.read_mesh('early.off')"));
  EXPECT_EQ(console.history(), QStringList{"formwork.read_mesh('early.off')"});
}

TEST(ConsoleScreenshot, DockShowsTheSession) {
  QMainWindow window;
  auto* dock = new QDockWidget("Python console", &window);
  auto* console = new PythonConsole(ScriptingInterpreter(), dock);
  dock->setWidget(console);
  window.addDockWidget(Qt::BottomDockWidgetArea, dock);
  window.setCentralWidget(new QWidget(&window));
  window.resize(640, 400);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  console->RunLine("import formwork");
  console->RunLine("def f():");
  console->RunLine("    return 2");
  console->RunLine("");
  console->RunLine("f()");
  console->RunLine("1 / 0");
  console->RunLine("formwork.make_panel_type('panel.plane')");
  QTest::qWait(50);
  const QImage image = dock->grab().toImage();
  ASSERT_FALSE(image.isNull());
  QSaveFile file(FORMWORK_GUI_CONSOLE_PNG);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  ASSERT_TRUE(image.convertToFormat(QImage::Format_RGB888).save(&file, "PNG"));
  ASSERT_TRUE(file.commit());
}

}  // namespace
}  // namespace formwork_gui
