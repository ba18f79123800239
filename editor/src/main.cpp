// kme-editor [FILE] [--robot R] [--connect HOST:PORT]
#include <cstdio>

#include <QApplication>
#include <QCommandLineParser>
#include <QStyleFactory>
#include <QTimer>

#include "behaviour/behaviour_dock.hpp"
#include "document.hpp"
#include "kme/behaviour_file.hpp"
#include "kme/formats/motion_file.hpp"
#include "file_actions.hpp"
#include "kme/client/client.hpp"
#include "main_window.hpp"
#include "record/record_bar.hpp"
#if KME_HAVE_BODY_VIEW
#include "body_view/body_dock.hpp"
#include "body_view/body_view.hpp"
#endif
#if KME_HAVE_SIM_CHECK
#include "refine/refine_dialog.hpp"
#include "sim_check/sim_check_dock.hpp"
#endif

int main(int argc, char** argv) {
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor"));
  QApplication::setOrganizationName(QStringLiteral("kme"));
  QApplication::setApplicationVersion(QStringLiteral("0.1.0"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));

  QCommandLineParser parser;
  parser.setApplicationDescription(QStringLiteral("KME motion editor: design robot motions as timed pose sequences"));
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("motion to open (%1), or a behaviour (.kbeh) for the Behaviour view").arg(QString::fromStdString(kme::motion_file_types())));
  QCommandLineOption robot(QStringLiteral("robot"), QStringLiteral("robot description: a bundled name (nao-rc) or a file"),
                           QStringLiteral("R"));
  QCommandLineOption connectTo(QStringLiteral("connect"), QStringLiteral("connect to a kme-server at start"),
                               QStringLiteral("HOST:PORT"));
  parser.addOption(robot);
  parser.addOption(connectTo);
  parser.process(app);
  if (parser.positionalArguments().size() > 1) {
    std::fprintf(stderr, "kme-editor: one motion file at a time (got %lld); see --help\n",
                 static_cast<long long>(parser.positionalArguments().size()));
    return 2;
  }

  kme::editor::MainWindow window;
#if KME_HAVE_BODY_VIEW
  // the 3D view needs OpenGL; without it everything else works, and the window says so
  QString noGL;
  const bool gl = kme::editor::openGLAvailable(&noGL);
  if (gl) kme::editor::installBodyView(&window);
#endif
#if KME_HAVE_SIM_CHECK
  kme::editor::installSimCheck(&window);
  kme::editor::installRefine(&window);
#endif
  auto* behaviour = kme::editor::installBehaviourView(&window);
  kme::editor::installRecorder(&window);  // Record beside Capture (issue 22)
  auto* files = window.files();
  if (parser.isSet(robot)) files->chooseRobot(parser.value(robot));
  // a .kbeh opens in the Behaviour view, a motion in the pose editor
  if (!parser.positionalArguments().isEmpty()) {
    const QString path = parser.positionalArguments().first();
    if (kme::is_behaviour_path(path.toStdString())) behaviour->openPath(path);
    else files->openPath(path);
  }
  if (parser.isSet(connectTo)) {
    std::string error;
    auto endpoint = kme::client::parse_endpoint(parser.value(connectTo).toStdString(), &error);
    if (endpoint) window.connectTo(QString::fromStdString(endpoint->host), endpoint->port);
    else window.showMessage(QStringLiteral("--connect %1: %2").arg(parser.value(connectTo), QString::fromStdString(error)), true);
  }
  window.show();
#if KME_HAVE_BODY_VIEW
  if (!gl) {
    window.showMessage(QStringLiteral("The 3D view is unavailable (%1); everything else works.").arg(noGL), true);
  }
#endif
  return app.exec();
}
