#pragma once
// rviz panel "tag_amcl/LocalizationPanel": the state of tag_amcl_node as
// text (state, particle count, spread, age of the last tag seed, from its
// ~status topic) and two buttons: global localization and re-seed from tags.
//
// The services are derived from the status topic, so the panel follows a
// node started under any name or namespace: status `/NS/NODE/status` gives
// `/NS/global_localization` (amcl's, in the node's namespace) and
// `/NS/NODE/reseed_from_tags`. The topic is edited in the panel and saved in
// the .rviz file ("Status Topic").

#ifndef Q_MOC_RUN  // moc cannot parse boost; keep ROS headers away from it
#include <ros/ros.h>
#include <rviz/panel.h>

#include "tag_amcl/LocalizationStatus.h"
#endif

#include <memory>
#include <string>

class QLabel;
class QLineEdit;
class QPushButton;
class QTimer;

namespace tag_amcl {

class ReplyChannel;

class LocalizationPanel : public rviz::Panel {
  Q_OBJECT

 public:
  explicit LocalizationPanel(QWidget* parent = nullptr);
  ~LocalizationPanel() override;

  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

  // Called on the GUI thread by the worker of a service call.
  void showServiceReply(const QString& service, bool ok, const QString& message);

 private Q_SLOTS:
  void statusTopicEdited();
  void globalLocalizationClicked();
  void reseedClicked();
  void refreshStaleness();

 private:
  void subscribe(const std::string& topic);
  // rviz runs the global callback queue on the GUI thread, so this may touch widgets.
  void statusReceived(const tag_amcl::LocalizationStatus::ConstPtr& status);
  void showNoStatus(const QString& why);
  std::string nodeNamespace() const;  // "/NS/NODE" of the status topic
  std::string globalLocalizationService() const;
  std::string reseedService() const;
  void setButtonsEnabled(bool enabled);

  ros::NodeHandle nh_;
  ros::Subscriber status_subscriber_;
  std::string status_topic_;
  ros::WallTime last_status_wall_;
  bool have_status_ = false;
  bool call_in_flight_ = false;
  std::shared_ptr<ReplyChannel> reply_channel_;

  QLineEdit* topic_edit_;
  QLabel* state_label_;
  QLabel* particles_label_;
  QLabel* sigma_label_;
  QLabel* seed_age_label_;
  QLabel* freshness_label_;
  QLabel* reply_label_;
  QPushButton* global_button_;
  QPushButton* reseed_button_;
  QTimer* staleness_timer_;
};

}  // namespace tag_amcl
