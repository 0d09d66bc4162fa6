#pragma once
// Watches one topic of a consumer for a second publisher of the same key (see
// duplicate_publishers.hpp): the error is logged once per key, naming both writers' GUID prefixes
// and what the operator should check; every switch between two active writers is counted, and the
// destructor logs the counts ("[publishers] ..."), so the end of a run says it too.
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <memory>
#include <string>

#include "jointflow/svc/duplicate_publishers.hpp"

namespace jointflow::svc {

class PublisherWatch {
 public:
  // `what` names a key in messages ("sensor", "joint"); `topic` the topic; `system_id` the
  // config's dds.system_id ("" = none), named in the advice.
  PublisherWatch(std::string what, std::string topic, std::string system_id);
  ~PublisherWatch();
  PublisherWatch(const PublisherWatch&) = delete;
  PublisherWatch& operator=(const PublisherWatch&) = delete;

  // Call for every valid sample taken; returns true if it came from a second active writer.
  bool observe(const std::string& key, const ::eprosima::fastdds::dds::SampleInfo& info);
  std::uint64_t total_conflicts() const { return d_.total_conflicts(); }

 private:
  std::string what_, topic_, system_id_;
  DuplicatePublishers d_;
};

// A watch for reader `r` of `topic`, or nullptr when `r` has EXCLUSIVE ownership: there several
// writers per key are the design (fail-over) and the reader only delivers the strongest one's.
std::unique_ptr<PublisherWatch> watch_publishers(::eprosima::fastdds::dds::DataReader* r, const std::string& what,
                                                 const std::string& system_id);

// "01.0f.3c.aa.…" (12 bytes): the participant part of a writer GUID, as Fast DDS tools print it.
std::string guid_prefix_text(const DuplicatePublishers::WriterId& w);

}  // namespace jointflow::svc
