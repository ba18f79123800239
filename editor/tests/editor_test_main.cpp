// editor_test: the offline tests (files, edits, undo, export, recovery, any robot) and the
// online ones against a real kme-server. Runs on the offscreen platform.
#include <QApplication>
#include <QStandardPaths>
#include <QStyleFactory>

#include "test_util.hpp"

int main(int argc, char** argv) {
  if (qEnvironmentVariableIsEmpty("QT_QPA_PLATFORM")) qputenv("QT_QPA_PLATFORM", "offscreen");
  QStandardPaths::setTestModeEnabled(true);  // settings and recovery files in a test location
  QApplication app(argc, argv);
  QApplication::setApplicationName(QStringLiteral("kme-editor-test"));
  QApplication::setOrganizationName(QStringLiteral("kme-test"));
  QApplication::setStyle(QStyleFactory::create(QStringLiteral("Fusion")));
  kme::editor::test::clearRecoveryDir();
  // KME_EDITOR_TESTS=offline or online runs one half (then test function names may follow)
  const QByteArray which = qgetenv("KME_EDITOR_TESTS");
  int failed = 0;
  if (which != "online") failed += kme::editor::test::runOfflineTests(argc, argv);
  if (which != "online") failed += kme::editor::test::runCurvesTests(argc, argv);
  if (which != "online") failed += kme::editor::test::runTimelineTests(argc, argv);
  if (which != "offline") failed += kme::editor::test::runOnlineTests(argc, argv);
  if (which != "offline") failed += kme::editor::test::runCurvesOnlineTests(argc, argv);
  return failed == 0 ? 0 : 1;
}
