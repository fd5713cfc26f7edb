// SPDX-License-Identifier: MIT
// The console widget. Input is a separate line edit rather than an editable transcript: the
// transcript then never needs guarding against edits above the prompt, and the line edit gives
// cursor movement, selection and undo for free.
#include "python_console.h"

#include <QFontDatabase>
#include <QHBoxLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QScrollBar>
#include <QTextCharFormat>
#include <QTextCursor>
#include <QVBoxLayout>

#include "python_console_echo.h"

namespace formwork_gui {

namespace {

// The name (dotted) that ends at `position` of `text`: what rlcompleter completes.
int NameStart(const QString& text, int position) {
  int start = position;
  while (start > 0) {
    const QChar c = text.at(start - 1);
    if (!(c.isLetterOrNumber() || c == '_' || c == '.')) break;
    --start;
  }
  return start;
}

QString CommonPrefix(const QStringList& words) {
  if (words.isEmpty()) return {};
  QString prefix = words.first();
  for (const QString& word : words) {
    int n = 0;
    while (n < prefix.size() && n < word.size() && prefix.at(n) == word.at(n)) ++n;
    prefix.truncate(n);
  }
  return prefix;
}

}  // namespace

// The input line. Tab must be taken in event(): QWidget::event turns it into focus navigation
// before keyPressEvent would see it.
class ConsoleInput : public QLineEdit {
 public:
  ConsoleInput(PythonConsole* console, QWidget* parent) : QLineEdit(parent), console_(console) {}

 protected:
  bool event(QEvent* event) override {
    if (event->type() == QEvent::KeyPress) {
      auto* key = static_cast<QKeyEvent*>(event);
      if (key->key() == Qt::Key_Tab && key->modifiers() == Qt::NoModifier) {
        console_->CompleteAtCursor();
        return true;
      }
    }
    return QLineEdit::event(event);
  }

  void keyPressEvent(QKeyEvent* event) override {
    switch (event->key()) {
      case Qt::Key_Return:
      case Qt::Key_Enter:
        console_->OnEnter();
        return;
      case Qt::Key_Up:
        console_->HistoryStep(-1);
        return;
      case Qt::Key_Down:
        console_->HistoryStep(+1);
        return;
      case Qt::Key_C:
        // Ctrl+C copies a selection as usual; without one it drops the unfinished block.
        if (event->modifiers() == Qt::ControlModifier && !hasSelectedText()) {
          console_->Interrupt();
          return;
        }
        break;
      default:
        break;
    }
    QLineEdit::keyPressEvent(event);
  }

 private:
  PythonConsole* console_;
};

PythonConsole::PythonConsole(formwork::python::Interpreter& interpreter, QWidget* parent)
    : QWidget(parent) {
  setObjectName("python_console");
  const QFont fixed = QFontDatabase::systemFont(QFontDatabase::FixedFont);

  transcript_ = new QPlainTextEdit(this);
  transcript_->setObjectName("python_console_transcript");
  transcript_->setReadOnly(true);
  transcript_->setFont(fixed);
  transcript_->setMaximumBlockCount(20000);  // a runaway print loop must not eat the memory
  transcript_->setUndoRedoEnabled(false);
  transcript_->setFocusPolicy(Qt::ClickFocus);

  prompt_label_ = new QLabel(this);
  prompt_label_->setFont(fixed);
  input_ = new ConsoleInput(this, this);
  input_->setObjectName("python_console_input");
  input_->setFont(fixed);
  input_->setFrame(false);

  auto* input_row = new QHBoxLayout;
  input_row->setContentsMargins(4, 0, 4, 2);
  input_row->setSpacing(0);
  input_row->addWidget(prompt_label_);
  input_row->addWidget(input_, 1);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addWidget(transcript_, 1);
  layout->addLayout(input_row);
  setFocusProxy(input_);

  console_ = std::make_unique<formwork::python::InteractiveConsole>(
      interpreter, [this](formwork::python::ConsoleStream stream, const std::string& text) {
        Append(QString::fromStdString(text),
               stream == formwork::python::ConsoleStream::kStderr ? StderrColour() : StdoutColour());
      });
  Append(QString("Python console: `formwork` is imported, `formwork.gui` gives the open "
                 "document and view. Tab completes, Up/Down recall, Ctrl+C drops a block.\n"),
         EchoColour());
  console_->Execute("import formwork\nimport formwork.gui\n");
  UpdatePrompt();

  for (const QString& line : ListenToEchoedCommands(this, [this](const QString& line) { EchoCommand(line); })) {
    EchoCommand(line);
  }
}

PythonConsole::~PythonConsole() {
  StopListeningToEchoedCommands(this);
  console_.reset();
}

QLineEdit* PythonConsole::input() const { return input_; }

bool PythonConsole::needs_more() const { return console_->NeedsMore(); }

QString PythonConsole::prompt() const {
  return console_->NeedsMore() ? formwork::python::InteractiveConsole::kContinuationPrompt
                               : formwork::python::InteractiveConsole::kPrompt;
}

void PythonConsole::UpdatePrompt() { prompt_label_->setText(prompt()); }

void PythonConsole::Append(const QString& text, const QColor& colour) {
  QTextCursor cursor(transcript_->document());
  cursor.movePosition(QTextCursor::End);
  QTextCharFormat format;
  format.setForeground(colour);
  cursor.insertText(text, format);
  QScrollBar* bar = transcript_->verticalScrollBar();
  bar->setValue(bar->maximum());
}

bool PythonConsole::RunLine(const QString& line) {
  Append(prompt() + line + "\n", InputColour());
  if (!line.trimmed().isEmpty() && (history_.isEmpty() || history_.last() != line)) history_.append(line);
  history_position_ = history_.size();
  pending_.clear();
  // What the line does to the window is the line itself: its GUI actions do not echo again.
  const EchoSuppression quiet;
  const bool more = console_->Push(line.toStdString());
  UpdatePrompt();
  return more;
}

void PythonConsole::EchoCommand(const QString& line) {
  Append("# " + line + "\n", EchoColour());
  if (history_.isEmpty() || history_.last() != line) history_.append(line);
  history_position_ = history_.size();
}

void PythonConsole::OnEnter() {
  const QString line = input_->text();
  input_->clear();
  RunLine(line);
}

void PythonConsole::HistoryStep(int direction) {
  if (history_.isEmpty()) return;
  if (history_position_ == history_.size()) pending_ = input_->text();
  history_position_ = std::max(0, std::min<int>(history_.size(), history_position_ + direction));
  input_->setText(history_position_ == history_.size() ? pending_ : history_.at(history_position_));
}

void PythonConsole::Interrupt() {
  Append(prompt() + input_->text() + "\nKeyboardInterrupt\n", StderrColour());
  input_->clear();
  console_->ResetBuffer();
  UpdatePrompt();
}

QStringList PythonConsole::Complete(const QString& text) {
  QStringList words;
  for (const std::string& word : console_->Completions(text.toStdString())) {
    const QString candidate = QString::fromStdString(word);
    if (!words.contains(candidate)) words.append(candidate);
  }
  return words;
}

void PythonConsole::CompleteAtCursor() {
  const QString text = input_->text();
  const int end = input_->cursorPosition();
  const int start = NameStart(text, end);
  const QString name = text.mid(start, end - start);
  // Tab on an empty name indents, as in Python's own console.
  if (name.isEmpty()) {
    input_->insert("    ");
    return;
  }
  const QStringList words = Complete(name);
  if (words.isEmpty()) return;
  const QString replacement = words.size() == 1 ? words.first() : CommonPrefix(words);
  if (words.size() > 1) Append(words.join("  ") + "\n", EchoColour());
  if (replacement.size() > name.size()) {
    input_->setText(text.left(start) + replacement + text.mid(end));
    input_->setCursorPosition(start + replacement.size());
  }
}

QString PythonConsole::Transcript() const { return transcript_->toPlainText(); }

}  // namespace formwork_gui
