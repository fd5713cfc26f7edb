// SPDX-License-Identifier: MIT
// Command-line parsing for formwork-gui with QCommandLineParser, done on the raw argv: the
// parser's parse() needs no application object, only helpText() does (it reads the program
// name from QCoreApplication), so a short-lived QCoreApplication is made for --help alone
// when none exists.
#include "command_line.h"

#include <optional>

#include <QCommandLineOption>
#include <QCommandLineParser>
#include <QCoreApplication>
#include <QRegularExpression>
#include <QStringList>

namespace formwork_gui {
namespace {

constexpr int kMinViewSide = 16;
// Large enough for print-quality screenshots, small enough to stay within GL texture limits.
constexpr int kMaxViewSide = 8192;

CommandLine UsageError(const QString& problem) {
  CommandLine result;
  result.exit_now = true;
  result.exit_code = 2;
  result.message = QStringLiteral("formwork-gui: %1 (see --help)").arg(problem);
  return result;
}

}  // namespace

QSize ParseViewSize(const QString& text) {
  static const QRegularExpression kPattern(QStringLiteral("^\\s*(\\d{1,5})\\s*[xX]\\s*(\\d{1,5})\\s*$"));
  const QRegularExpressionMatch match = kPattern.match(text);
  if (!match.hasMatch()) return QSize();
  const int width = match.captured(1).toInt();
  const int height = match.captured(2).toInt();
  if (width < kMinViewSide || height < kMinViewSide || width > kMaxViewSide ||
      height > kMaxViewSide) {
    return QSize();
  }
  return QSize(width, height);
}

CommandLine ParseCommandLine(int argc, char** argv) {
  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral(
      "Formwork workbench: opens a session (.session.json), a triangle mesh (OFF, OBJ, PLY, "
      "STL), a photo or a paneling design.\n"
      "Drag to rotate, right-drag or wheel to zoom, middle-drag or Shift+drag to pan, "
      "R to reset the view."));
  // Our own help option rather than addHelpOption(): that one adds --help-all, which lists
  // Qt's options (-platform, -style ...) that this early parse does not accept.
  const QCommandLineOption help_option({QStringLiteral("h"), QStringLiteral("help")},
                                       QStringLiteral("Show this help and exit."));
  const QCommandLineOption version_option({QStringLiteral("v"), QStringLiteral("version")},
                                          QStringLiteral("Show the version and exit."));
  const QCommandLineOption screenshot_option(
      QStringLiteral("screenshot"),
      QStringLiteral("Render MESH once, save the view as a PNG to FILE and exit (0 on success)."),
      QStringLiteral("FILE"));
  const QCommandLineOption size_option(
      QStringLiteral("size"),
      QStringLiteral("Size of the 3D view and of the screenshot in pixels (default 1024x768)."),
      QStringLiteral("WxH"));
  const QCommandLineOption map_option(
      QStringLiteral("map"),
      QStringLiteral("Show a scalar map with its legend: kappa1, kappa2, mean, gaussian, "
                     "kappa1_change, kappa2_change, kappa1_error, kappa2_error, energy (per face, of a solved "
                     "mesh session), energy:TERM or field:NAME."),
      QStringLiteral("NAME"));
  parser.addOption(help_option);
  parser.addOption(map_option);
  parser.addOption(version_option);
  parser.addOption(screenshot_option);
  parser.addOption(size_option);
  parser.addPositionalArgument(QStringLiteral("MESH"),
                               QStringLiteral("Session (.session.json), mesh (.off .obj .ply .stl), photo or paneling design to open."),
                               QStringLiteral("[MESH]"));

  QStringList arguments;
  for (int i = 0; i < argc; ++i) arguments << QString::fromLocal8Bit(argv[i]);

  const bool parsed = parser.parse(arguments);
  // --help wins over other mistakes on the same line, as users type it to find the mistake.
  if (parser.isSet(help_option)) {
    CommandLine result;
    result.exit_now = true;
    // Only when there is no application yet: a second one would replace, then clear, the
    // instance pointer of the first.
    std::optional<QCoreApplication> help_app;
    if (QCoreApplication::instance() == nullptr) help_app.emplace(argc, argv);
    result.message = parser.helpText();
    return result;
  }
  if (!parsed) {
    QString problem = parser.errorText();  // Qt ends it with a period; ours add "(see --help)"
    if (problem.endsWith(QLatin1Char('.'))) problem.chop(1);
    return UsageError(problem);
  }
  if (parser.isSet(version_option)) {
    CommandLine result;
    result.exit_now = true;
    result.message = QStringLiteral("formwork-gui %1\n").arg(QCoreApplication::applicationVersion());
    return result;
  }

  CommandLine result;
  const QStringList positional = parser.positionalArguments();
  if (positional.size() > 1) {
    return UsageError(QStringLiteral("expected at most one MESH, got %1").arg(positional.size()));
  }
  if (!positional.isEmpty()) result.options.mesh_path = positional.front();

  if (parser.isSet(size_option)) {
    const QString text = parser.value(size_option);
    result.options.view_size = ParseViewSize(text);
    if (!result.options.view_size.isValid()) {
      return UsageError(QStringLiteral("--size '%1' is not WxH with sides from %2 to %3")
                            .arg(text)
                            .arg(kMinViewSide)
                            .arg(kMaxViewSide));
    }
  }
  if (parser.isSet(map_option)) {
    static const QStringList kMaps = {"kappa1", "kappa2", "mean", "gaussian", "kappa1_change",
                                      "kappa2_change", "kappa1_error", "kappa2_error", "energy"};
    result.options.map = parser.value(map_option);
    const auto has_name_after = [&](const char* prefix) {
      const QString p = QString::fromLatin1(prefix);
      return result.options.map.startsWith(p) && result.options.map.size() > p.size();
    };
    if (!kMaps.contains(result.options.map) && !has_name_after("field:") && !has_name_after("energy:")) {
      return UsageError(QStringLiteral("--map '%1' is not one of %2, energy:TERM or field:NAME")
                            .arg(result.options.map, kMaps.join(", ")));
    }
    if (result.options.mesh_path.isEmpty()) {
      return UsageError(QStringLiteral("--map needs a MESH"));
    }
  }
  if (parser.isSet(screenshot_option)) {
    result.options.screenshot_path = parser.value(screenshot_option);
    if (result.options.screenshot_path.isEmpty()) {
      return UsageError(QStringLiteral("--screenshot needs a file name"));
    }
    // A screenshot of an empty scene is never what the caller meant.
    if (result.options.mesh_path.isEmpty()) {
      return UsageError(QStringLiteral("--screenshot needs a MESH"));
    }
  }
  return result;
}

}  // namespace formwork_gui
