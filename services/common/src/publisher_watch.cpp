#include "jointflow/svc/publisher_watch.hpp"

#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TopicDescription.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>

namespace jointflow::svc {

std::string guid_prefix_text(const DuplicatePublishers::WriterId& w) {
  std::string s;
  char b[4];
  for (int i = 0; i < 12; ++i) {
    std::snprintf(b, sizeof b, i ? ".%02x" : "%02x", w[i]);
    s += b;
  }
  return s;
}

PublisherWatch::PublisherWatch(std::string what, std::string topic, std::string system_id)
    : what_(std::move(what)), topic_(std::move(topic)), system_id_(std::move(system_id)) {}

PublisherWatch::~PublisherWatch() {
  for (const auto& [key, k] : d_.keys())
    if (k.conflicts)
      spdlog::error("[publishers] {} {} on {}: {} switches between two publishers at once", what_, key, topic_,
                    k.conflicts);
}

std::unique_ptr<PublisherWatch> watch_publishers(::eprosima::fastdds::dds::DataReader* r, const std::string& what,
                                                 const std::string& system_id) {
  if (!r || r->get_qos().ownership().kind == ::eprosima::fastdds::dds::EXCLUSIVE_OWNERSHIP_QOS) return nullptr;
  return std::make_unique<PublisherWatch>(what, r->get_topicdescription()->get_name(), system_id);
}

bool PublisherWatch::observe(const std::string& key, const ::eprosima::fastdds::dds::SampleInfo& info) {
  DuplicatePublishers::WriterId w{};
  const auto& h = info.publication_handle;  // Fast DDS: the writer's GUID (prefix + entity id)
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = h.value[i];
  const auto now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                       std::chrono::steady_clock::now().time_since_epoch()).count();
  const auto o = d_.observe(key, w, now);
  if (o.kind == DuplicatePublishers::Kind::Takeover)
    spdlog::info("{} {} on {}: a new publisher (GUID prefix {}) took over from {} (a restart; if both go on "
                 "sending, an error follows)", what_, key, topic_, guid_prefix_text(w), guid_prefix_text(o.previous));
  if (o.first_conflict)
    spdlog::error("{} {} on {}: TWO PUBLISHERS at once (GUID prefixes {} and {}) in system '{}': their data "
                  "is mixed and this pipeline's output is not to be trusted. Check that no second {} runs "
                  "for this system, and that every exoskeleton on this DDS domain has its own dds.system_id "
                  "(fastdds discovery tools list the participants). Every switch between them is counted in "
                  "the [publishers] line at exit.",
                  what_, key, topic_, guid_prefix_text(o.previous), guid_prefix_text(w), system_id_,
                  what_ == "sensor" ? "jointflow-gateway (or board) with this sensor id" : "jointflow-fitter");
  return o.kind == DuplicatePublishers::Kind::Conflict;
}

}  // namespace jointflow::svc
