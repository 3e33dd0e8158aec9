// localization_panel_probe: the rviz Localization panel without rviz, for
// ThreadSanitizer (scripts/sanitize.sh thread). rviz itself is not built
// with the sanitizer and needs OpenGL; the panel is a plain QWidget, so this
// program makes a QApplication (offscreen platform), creates the panel, and
// drives the global callback queue from a Qt timer on the GUI thread as rviz
// does. It presses "Re-seed from tags" every `--press-every` seconds (a
// detached worker thread calls the service and posts the reply back), and
// at the end destroys the panel with a call possibly still in flight.
//
// Usage: localization_panel_probe [--seconds S] [--press-every S]
// Prints the states it saw; exits 1 when no status arrived.
#include <ros/ros.h>

#include <QApplication>
#include <QLabel>
#include <QMetaObject>
#include <QTimer>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <set>
#include <string>

#include "tag_amcl/rviz/localization_panel.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "localization_panel_probe", ros::init_options::AnonymousName);
  double seconds = 20.0, press_every = 2.0;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--press-every") == 0) press_every = std::atof(argv[++i]);
  }
  if (qgetenv("QT_QPA_PLATFORM").isEmpty()) qputenv("QT_QPA_PLATFORM", "offscreen");
  QApplication app(argc, argv);
  ros::NodeHandle nh;  // keeps roscpp up for the panel's lifetime

  auto* panel = new tag_amcl::LocalizationPanel;
  std::set<std::string> states;
  int presses = 0;

  QTimer spin;  // rviz: ros::spinOnce() on the GUI thread
  QObject::connect(&spin, &QTimer::timeout, [&] {
    ros::spinOnce();
    if (panel == nullptr) return;
    for (QLabel* label : panel->findChildren<QLabel*>()) {
      const std::string text = label->text().toStdString();
      if (text == "UNINITIALIZED" || text == "GLOBAL" || text == "CONVERGING" || text == "TRACKING" ||
          text == "KIDNAPPED")
        states.insert(text);
    }
    if (!ros::ok()) app.quit();
  });
  spin.start(10);
  QTimer press;
  QObject::connect(&press, &QTimer::timeout, [&] {
    ++presses;
    if (panel != nullptr) QMetaObject::invokeMethod(panel, "reseedClicked", Qt::DirectConnection);
  });
  press.start(static_cast<int>(press_every * 1000));
  QTimer::singleShot(static_cast<int>(seconds * 1000), [&] {
    // A press just before the end: its worker may still run when the panel goes.
    QMetaObject::invokeMethod(panel, "reseedClicked", Qt::DirectConnection);
    delete panel;
    panel = nullptr;
    press.stop();
    // Longer than the panel's service wait (2 s): its workers end before exit.
    QTimer::singleShot(3000, [&] { app.quit(); });
  });
  app.exec();
  std::string seen;
  for (const auto& s : states) seen += " " + s;
  std::printf("localization_panel_probe: %d presses, states seen:%s\n", presses, seen.c_str());
  return states.empty() ? 1 : 0;
}
