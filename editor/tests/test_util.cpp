#include "test_util.hpp"

#include <cmath>

#include <QDir>
#include <QSettings>
#include <QFile>
#include <QTest>

#include <vector>

#include "kme/client/client.hpp"
#include "recovery.hpp"

namespace kme::editor::test {

QString dataFile(const QString& relative) { return QStringLiteral(KME_DATA_DIR "/") + relative; }
QString legacyFile(const QString& relative) { return QStringLiteral(KME_FIXTURES_DIR "/legacy/") + relative; }

QString writeArmRobot(const QTemporaryDir& dir) {
  QString xml = QStringLiteral("<?xml version=\"1.0\"?>\n<Robot>\n<name>arm6</name>\n<manufacturer>test</manufacturer>\n"
                               "<type>arm</type>\n<JointNumber>6</JointNumber>\n");
  const char* names[] = {"base_yaw", "shoulder", "elbow", "wrist_pitch", "wrist_roll", "gripper"};
  for (int i = 0; i < 6; ++i)
    xml += QStringLiteral("<Joint><name>%1</name><minBound>-1.5</minBound><maxBound>1.5</maxBound><step>0.01</step>"
                          "<color>#40A060</color><coupledWith>None</coupledWith><couplingType>None</couplingType>"
                          "<indexOrder>%2</indexOrder></Joint>\n")
               .arg(QLatin1String(names[i]))
               .arg(i);
  xml += QStringLiteral("</Robot>\n");
  QString path = dir.filePath(QStringLiteral("arm6.xml"));
  QFile f(path);
  if (f.open(QIODevice::WriteOnly)) f.write(xml.toUtf8());
  return path;
}

double maxDifference(const kme::Motion& a, const kme::Motion& b) {
  if (a.poses.size() != b.poses.size() || a.joints != b.joints) return 1e9;
  double worst = 0;
  for (std::size_t p = 0; p < a.poses.size(); ++p) {
    const auto& x = a.poses[p];
    const auto& y = b.poses[p];
    if (x.values.size() != y.values.size()) return 1e9;
    worst = std::max(worst, std::abs(x.time - y.time));
    for (std::size_t j = 0; j < x.values.size(); ++j) {
      if (x.values[j].has_value() != y.values[j].has_value()) return 1e9;
      if (x.values[j]) worst = std::max(worst, std::abs(*x.values[j] - *y.values[j]));
    }
  }
  return worst;
}

bool waitFor(const std::function<bool()>& pred, int timeoutMs) { return QTest::qWaitFor(pred, timeoutMs); }

bool loopTimePasses(kme::client::Connection& c, double seconds, int timeoutMs) {
  const auto first = c.status();
  if (!first) return false;
  const double until = first->time + seconds;
  bool failed = false;
  const bool passed = waitFor([&] {
    const auto now = c.status();
    failed = !now;
    return failed || now->time >= until;
  }, timeoutMs);
  return passed && !failed;
}

int runTestClass(QObject& tests, int argc, char** argv) {
  std::vector<char*> args{argv[0]};
  bool named = false, mine = false;
  for (int i = 1; i < argc; ++i) {
    const QByteArray a(argv[i]);
    // a test function name (QTest options start with '-'; "name:data" selects a data row)
    const bool isName = !a.startsWith('-') && (i == 1 || !QByteArray(argv[i - 1]).startsWith("-o"));
    if (!isName) {
      args.push_back(argv[i]);
      continue;
    }
    named = true;
    const QByteArray function = a.left(a.indexOf(':') < 0 ? a.size() : a.indexOf(':'));
    if (tests.metaObject()->indexOfMethod(function + "()") >= 0) {
      args.push_back(argv[i]);
      mine = true;
    }
  }
  if (named && !mine) return 0;
  return QTest::qExec(&tests, static_cast<int>(args.size()), args.data());
}

void clearRecoveryDir() {
  QDir(Recovery::defaultDir()).removeRecursively();
  // what the editor keeps per user between sessions: every test starts without it
  QSettings settings;
  settings.remove(QStringLiteral("couplings"));
  settings.remove(QStringLiteral("layout"));
}

}  // namespace kme::editor::test
