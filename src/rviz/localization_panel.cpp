#include "tag_amcl/rviz/localization_panel.h"

#include <pluginlib/class_list_macros.hpp>
#include <ros/names.h>
#include <ros/service.h>
#include <std_srvs/Empty.h>
#include <std_srvs/Trigger.h>

#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <mutex>
#include <thread>
#include <utility>

namespace tag_amcl {

constexpr char kDefaultStatusTopic[] = "/tag_amcl/status";
constexpr char kStatusTopicKey[] = "Status Topic";
// A service that is not there must not leave the buttons disabled for long.
constexpr int32_t kServiceWaitMilliseconds = 2000;

// Carries a service reply from a worker thread to the panel on the GUI
// thread. The panel detaches it in its destructor, so a reply that arrives
// after the panel is gone is dropped instead of touching freed memory (Qt
// removes events already posted to an object when the object is destroyed).
class ReplyChannel {
 public:
  explicit ReplyChannel(LocalizationPanel* panel) : panel_(panel) {}

  void detach() {
    std::lock_guard<std::mutex> lock(mutex_);
    panel_ = nullptr;
  }

  void post(const QString& service, bool ok, const QString& message) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (panel_ == nullptr) return;
    LocalizationPanel* panel = panel_;
    QMetaObject::invokeMethod(
        panel, [panel, service, ok, message] { panel->showServiceReply(service, ok, message); },
        Qt::QueuedConnection);
  }

 private:
  std::mutex mutex_;
  LocalizationPanel* panel_;
};

namespace {

// Calls `name` on a detached thread (a blocking roscpp call must not freeze
// rviz) and posts the outcome. `describe` makes the reply text from the
// service's response after a successful call.
template <class Service, class Describe>
void CallInBackground(std::shared_ptr<ReplyChannel> channel, std::string name, Describe describe) {
  std::thread([channel = std::move(channel), name = std::move(name), describe] {
    const QString service = QString::fromStdString(name);
    if (!ros::service::waitForService(name, kServiceWaitMilliseconds)) {
      channel->post(service, false,
                    QString("not available after %1 s (is tag_amcl_node running?)")
                        .arg(kServiceWaitMilliseconds / 1000.0));
      return;
    }
    Service call;
    if (!ros::service::call(name, call)) {
      channel->post(service, false, "the call failed");
      return;
    }
    bool ok = true;
    const QString message = describe(call, &ok);
    channel->post(service, ok, message);
  }).detach();
}

QString StateColour(uint8_t state) {
  switch (state) {
    case LocalizationStatus::TRACKING: return "#2e7d32";
    case LocalizationStatus::CONVERGING:
    case LocalizationStatus::GLOBAL: return "#e08a00";
    case LocalizationStatus::KIDNAPPED: return "#c62828";
    default: return "#616161";
  }
}

QString Metres(double value) { return QString::number(value, 'f', 3) + " m"; }

}  // namespace

LocalizationPanel::LocalizationPanel(QWidget* parent)
    : rviz::Panel(parent), reply_channel_(std::make_shared<ReplyChannel>(this)) {
  topic_edit_ = new QLineEdit(kDefaultStatusTopic);
  topic_edit_->setToolTip("tag_amcl/LocalizationStatus topic of tag_amcl_node (its ~status)");
  state_label_ = new QLabel;
  state_label_->setStyleSheet("font-weight: bold; font-size: 14pt;");
  particles_label_ = new QLabel("-");
  sigma_label_ = new QLabel("-");
  seed_age_label_ = new QLabel("-");
  freshness_label_ = new QLabel;
  freshness_label_->setStyleSheet("color: #757575;");
  // One line, elided: a long reply must not resize the panel (and move the buttons).
  reply_label_ = new QLabel;
  reply_label_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  global_button_ = new QPushButton("Global localization");
  reseed_button_ = new QPushButton("Re-seed from tags");

  auto* state_row = new QHBoxLayout;
  state_row->addWidget(state_label_);
  state_row->addStretch(1);
  state_row->addWidget(freshness_label_);
  auto* form = new QFormLayout;
  form->addRow("Status topic", topic_edit_);
  form->addRow("State", state_row);
  form->addRow("Particles", particles_label_);
  form->addRow("Spread", sigma_label_);
  form->addRow("Last tag seed", seed_age_label_);
  auto* buttons = new QHBoxLayout;
  buttons->addWidget(global_button_);
  buttons->addWidget(reseed_button_);
  auto* layout = new QVBoxLayout;
  layout->setContentsMargins(6, 4, 6, 4);
  layout->addLayout(form);
  layout->addLayout(buttons);
  layout->addWidget(reply_label_);
  layout->addStretch(1);
  setLayout(layout);

  staleness_timer_ = new QTimer(this);
  connect(staleness_timer_, SIGNAL(timeout()), this, SLOT(refreshStaleness()));
  connect(topic_edit_, SIGNAL(editingFinished()), this, SLOT(statusTopicEdited()));
  connect(global_button_, SIGNAL(clicked()), this, SLOT(globalLocalizationClicked()));
  connect(reseed_button_, SIGNAL(clicked()), this, SLOT(reseedClicked()));

  subscribe(kDefaultStatusTopic);
  staleness_timer_->start(500);
}

LocalizationPanel::~LocalizationPanel() { reply_channel_->detach(); }

void LocalizationPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString topic;
  if (config.mapGetString(kStatusTopicKey, &topic) && !topic.isEmpty()) {
    topic_edit_->setText(topic);
    subscribe(topic.toStdString());
  }
}

void LocalizationPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue(kStatusTopicKey, QString::fromStdString(status_topic_));
}

void LocalizationPanel::statusTopicEdited() {
  const std::string topic = topic_edit_->text().trimmed().toStdString();
  if (topic.empty() || topic == status_topic_) return;
  subscribe(topic);
  Q_EMIT configChanged();
}

void LocalizationPanel::subscribe(const std::string& topic) {
  std::string resolved;
  try {
    resolved = ros::names::resolve(topic);
  } catch (const ros::InvalidNameException& e) {
    showNoStatus(QString("not a topic name: %1").arg(e.what()));
    return;
  }
  status_topic_ = resolved;
  topic_edit_->setText(QString::fromStdString(resolved));
  have_status_ = false;
  status_subscriber_ = nh_.subscribe(resolved, 5, &LocalizationPanel::statusReceived, this);
  showNoStatus(QString("waiting for %1").arg(QString::fromStdString(resolved)));
  const QString services = QString("Services: %1, %2")
                               .arg(QString::fromStdString(globalLocalizationService()),
                                    QString::fromStdString(reseedService()));
  global_button_->setToolTip(services);
  reseed_button_->setToolTip(services);
}

void LocalizationPanel::showNoStatus(const QString& why) {
  state_label_->setText("no status");
  state_label_->setStyleSheet("font-weight: bold; font-size: 14pt; color: #616161;");
  particles_label_->setText("-");
  sigma_label_->setText("-");
  seed_age_label_->setText("-");
  freshness_label_->setText(why);
}

void LocalizationPanel::statusReceived(const tag_amcl::LocalizationStatus::ConstPtr& status) {
  have_status_ = true;
  last_status_wall_ = ros::WallTime::now();
  state_label_->setText(QString::fromStdString(status->state_name));
  state_label_->setStyleSheet(QString("font-weight: bold; font-size: 14pt; color: %1;")
                                  .arg(StateColour(status->state)));
  particles_label_->setText(QString::number(status->particle_count));
  sigma_label_->setText(QString("x %1   y %2   yaw %3 rad (%4°)")
                            .arg(Metres(status->sigma_x), Metres(status->sigma_y))
                            .arg(status->sigma_yaw, 0, 'f', 3)
                            .arg(status->sigma_yaw * 180.0 / M_PI, 0, 'f', 1));
  seed_age_label_->setText(status->last_seed_age < 0.0
                               ? QString("none yet")
                               : QString("%1 s ago").arg(status->last_seed_age, 0, 'f', 1));
  refreshStaleness();
}

void LocalizationPanel::refreshStaleness() {
  if (!have_status_) return;
  // The node publishes after each filter update; a robot standing still
  // makes no updates, so an old status is not by itself an error.
  const double age = (ros::WallTime::now() - last_status_wall_).toSec();
  freshness_label_->setText(age < 1.0 ? QString("updated now")
                                      : QString("updated %1 s ago").arg(age, 0, 'f', 0));
}

std::string LocalizationPanel::nodeNamespace() const { return ros::names::parentNamespace(status_topic_); }

std::string LocalizationPanel::globalLocalizationService() const {
  return ros::names::append(ros::names::parentNamespace(nodeNamespace()), "global_localization");
}

std::string LocalizationPanel::reseedService() const {
  return ros::names::append(nodeNamespace(), "reseed_from_tags");
}

void LocalizationPanel::setButtonsEnabled(bool enabled) {
  global_button_->setEnabled(enabled);
  reseed_button_->setEnabled(enabled);
}

void LocalizationPanel::globalLocalizationClicked() {
  if (call_in_flight_) return;
  call_in_flight_ = true;
  setButtonsEnabled(false);
  reply_label_->setText(QString("calling %1 ...").arg(QString::fromStdString(globalLocalizationService())));
  CallInBackground<std_srvs::Empty>(reply_channel_, globalLocalizationService(),
                                    [](std_srvs::Empty&, bool*) {
                                      return QString("particles spread over the free space");
                                    });
}

void LocalizationPanel::reseedClicked() {
  if (call_in_flight_) return;
  call_in_flight_ = true;
  setButtonsEnabled(false);
  reply_label_->setText(QString("calling %1 ...").arg(QString::fromStdString(reseedService())));
  CallInBackground<std_srvs::Trigger>(reply_channel_, reseedService(),
                                      [](std_srvs::Trigger& call, bool* ok) {
                                        *ok = call.response.success;
                                        return QString::fromStdString(call.response.message);
                                      });
}

void LocalizationPanel::showServiceReply(const QString& service, bool ok, const QString& message) {
  call_in_flight_ = false;
  setButtonsEnabled(true);
  const QString text = QString("%1: %2").arg(service, message);
  reply_label_->setStyleSheet(ok ? "color: #2e7d32;" : "color: #c62828;");
  reply_label_->setToolTip(text);
  reply_label_->setText(reply_label_->fontMetrics().elidedText(text, Qt::ElideRight, reply_label_->width()));
}

}  // namespace tag_amcl

PLUGINLIB_EXPORT_CLASS(tag_amcl::LocalizationPanel, rviz::Panel)
