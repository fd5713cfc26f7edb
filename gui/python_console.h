// SPDX-License-Identifier: MIT
// The Python console dock's widget: a read-only transcript above a one-line input with the
// prompt, over formwork::python::InteractiveConsole. Enter runs the line (a block runs once
// complete, with "... " as prompt until then), Up and Down walk the history, Tab completes the
// name before the cursor, Ctrl+C drops an unfinished block. Only built with FORMWORK_BUILD_PYTHON
// (FORMWORK_GUI_HAVE_PYTHON defined).
#pragma once

#include <memory>

#include <QColor>
#include <QString>
#include <QStringList>
#include <QWidget>

#include "formwork/python_console.h"

class QLabel;
class QLineEdit;
class QPlainTextEdit;

namespace formwork_gui {

class ConsoleInput;

class PythonConsole : public QWidget {
  Q_OBJECT

 public:
  /// A console on `interpreter`, which must outlive it (ScriptingInterpreter() does). Runs
  /// `import formwork` and, inside the application, `import formwork.gui` in its namespace, and
  /// starts listening to EchoCommand (taking over the lines echoed before it existed).
  explicit PythonConsole(formwork::python::Interpreter& interpreter, QWidget* parent = nullptr);
  ~PythonConsole() override;

  /// Runs `line` as if typed at the prompt and Enter pressed: echoes it after the prompt,
  /// adds it to the history (unless blank), pushes it. Returns true if the block needs more.
  bool RunLine(const QString& line);
  /// Shows `line` as a comment-coloured entry and appends it to the history without running it.
  void EchoCommand(const QString& line);

  /// Completions of the name that ends at the input's cursor, and what Tab does with them: one
  /// replaces the name, several insert their common prefix and are listed in the transcript.
  QStringList Complete(const QString& text);
  void CompleteAtCursor();

  /// The transcript as plain text, for tests and "copy all".
  QString Transcript() const;
  QStringList history() const { return history_; }
  bool needs_more() const;
  QString prompt() const;

  QPlainTextEdit* transcript_view() const { return transcript_; }
  QLineEdit* input() const;

  /// Colours of the transcript: standard output, standard error (tracebacks), the user's input
  /// and echoed GUI commands.
  static QColor StdoutColour() { return QColor(0x20, 0x20, 0x20); }
  static QColor StderrColour() { return QColor(0xb0, 0x00, 0x20); }
  static QColor InputColour() { return QColor(0x10, 0x40, 0x90); }
  static QColor EchoColour() { return QColor(0x60, 0x70, 0x60); }

 private:
  void Append(const QString& text, const QColor& colour);
  void OnEnter();
  void HistoryStep(int direction);
  void Interrupt();
  void UpdatePrompt();

  std::unique_ptr<formwork::python::InteractiveConsole> console_;
  QPlainTextEdit* transcript_ = nullptr;
  QLabel* prompt_label_ = nullptr;
  ConsoleInput* input_ = nullptr;
  QStringList history_;
  // Position while walking the history: history_.size() is the line being typed, kept in
  // pending_ while Up shows older ones.
  int history_position_ = 0;
  QString pending_;
  friend class ConsoleInput;
};

}  // namespace formwork_gui
