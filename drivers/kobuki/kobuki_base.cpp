#include "drivers/kobuki/kobuki_base.hpp"

#include "drivers/kobuki/kobuki_codec.hpp"
#include "drivers/kobuki/kobuki_link.hpp"

namespace testbed::drivers {
namespace {

class KobukiGyro : public hal::Gyro {
 public:
  explicit KobukiGyro(std::shared_ptr<KobukiLink> link) : link_(std::move(link)) {}
  hal::ReadStatus Read(std::int64_t until_ns, std::vector<hal::GyroSample>* out) override {
    return link_->TakeGyro(until_ns, out);
  }
  std::string LastError() const override { return link_->LastError(); }

 private:
  std::shared_ptr<KobukiLink> link_;
};

}  // namespace

KobukiBase::KobukiBase(std::shared_ptr<KobukiLink> link, double wheel_base_m)
    : link_(std::move(link)), wheel_base_m_(wheel_base_m) {}

KobukiBase::~KobukiBase() = default;

hal::ReadStatus KobukiBase::ReadEncoders(std::int64_t until_ns,
                                         std::vector<hal::WheelEncoderSample>* out) {
  return link_->TakeEncoders(until_ns, out);
}

void KobukiBase::SetVelocity(const hal::VelocityCommand& command) {
  link_->SetCommand(
      kobuki::BaseControlFromVelocity(command.linear, command.angular, wheel_base_m_));
}

std::string KobukiBase::LastError() const { return link_->LastError(); }

std::unique_ptr<hal::Gyro> KobukiBase::MakeGyro() const {
  return std::make_unique<KobukiGyro>(link_);
}

KobukiStats KobukiBase::Stats() const { return link_->Stats(); }

std::unique_ptr<KobukiBase> MakeKobukiBase(const KobukiOptions& options, const hal::Clock* clock,
                                           std::string* error) {
  std::shared_ptr<KobukiLink> link = KobukiLink::Open(options, clock, error);
  if (!link) return nullptr;
  return std::make_unique<KobukiBase>(std::move(link), options.wheel_base_m);
}

}  // namespace testbed::drivers
