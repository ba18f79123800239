// Helpers shared by the editor tests.
#pragma once

#include <functional>

#include <QObject>
#include <QString>
#include <QTemporaryDir>

#include "kme/motion.hpp"

namespace kme::client {
class Connection;
}

namespace kme::editor::test {

QString dataFile(const QString& relative);    // in data/ of the source tree
QString legacyFile(const QString& relative);  // in testing/data/legacy (original-format fixtures)
// a 6-joint arm description (no Nao names, no chains) in dir; returns its path
QString writeArmRobot(const QTemporaryDir& dir);
// the largest |a-b| over every set value (and 1e9 when the shapes differ)
double maxDifference(const kme::Motion& a, const kme::Motion& b);
// spins the event loop until pred() or timeout
bool waitFor(const std::function<bool()>& pred, int timeoutMs = 5000);
// spins the event loop until the server's loop clock (status time, asked on `c`) has run `seconds`
// past what it says now: a window in which nothing may change, counted in the loop's own time
// however slow the machine is (kme/testing/server_waits.hpp's loop_time_passes, with the editor's
// events handled meanwhile). False when a status request fails or timeoutMs passes first
bool loopTimePasses(kme::client::Connection& c, double seconds, int timeoutMs = 20000);
// removes every autosave of earlier test runs
// removes the recovery files and the settings kept per user (couplings, layout)
void clearRecoveryDir();

// QTest::qExec for one test class; test function names among the arguments that the class does not
// have are left out, and when names were given but none is the class's, it does not run (returns 0)
int runTestClass(QObject& tests, int argc, char** argv);

int runOfflineTests(int argc, char** argv);
int runOnlineTests(int argc, char** argv);
int runCurvesTests(int argc, char** argv);        // curves_test.cpp
int runTimelineTests(int argc, char** argv);      // timeline_test.cpp
int runCurvesOnlineTests(int argc, char** argv);  // curves_online_test.cpp

}  // namespace kme::editor::test
