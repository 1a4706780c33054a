// Discovers the 7 wire types of a running pursuit from the wire with Cyclone DDS's type discovery, linking no
// generated code: each topic's writer from DCPSPublication (its type name and XTypes type information), the
// type object (member names) with dds_get_typeobj, a topic descriptor with dds_create_topic_descriptor
// (DDS_FIND_SCOPE_GLOBAL: type lookup requests to the writer), then a reader of that topic whose samples are
// taken as serialized data (dds_takecdr) and printed by Cyclone (ddsi_serdata_print). Prints what it found
// (discovery_report.hpp); exit 1 naming what was not found within --timeout. One thread.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <dds/ddsi/ddsi_typelib.h>
#include <dds/ddsi/ddsi_xt_typeinfo.h>

#include <memory>
#include <thread>

#include "discovery_report.hpp"

namespace {

const char* const kProgram = "cyclonedds_typeinfo";

// One topic: its report and the Cyclone entities that resolve and read it.
struct Topic {
  typeinfo::TopicReport report;
  dds_typeinfo_t* type_info = nullptr;  // a copy of the writer's, from DCPSPublication
  dds_qos_t* qos = nullptr;             // the writer's reliability and durability, for our reader
  dds_entity_t reader = 0;
  int samples = 0;
};

// The member names of the complete struct type object of `info`, or why not.
bool resolveMembers(dds_entity_t participant, Topic& t) {
  dds_typeobj_t* obj = nullptr;
  const dds_return_t rc =
      dds_get_typeobj(participant, ddsi_typeinfo_complete_typeid(t.type_info), DDS_SECS(1), &obj);
  if (rc != DDS_RETCODE_OK) {
    t.report.missing = std::string("dds_get_typeobj: ") + dds_strretcode(rc);
    return false;
  }
  const auto* x = reinterpret_cast<const DDS_XTypes_TypeObject*>(obj);
  if (x->_d == DDS_XTypes_EK_COMPLETE && x->_u.complete._d == DDS_XTypes_TK_STRUCTURE) {
    const auto& seq = x->_u.complete._u.struct_type.member_seq;
    for (uint32_t i = 0; i < seq._length; i++) t.report.members.emplace_back(seq._buffer[i].detail.name);
  } else {
    t.report.missing = "the type object is not a complete struct";
  }
  dds_free_typeobj(obj);
  return !t.report.members.empty();
}

// A reader of the topic with the type Cyclone built from the type information (type lookup when needed).
bool createReader(dds_entity_t participant, Topic& t) {
  dds_topic_descriptor_t* desc = nullptr;
  dds_return_t rc =
      dds_create_topic_descriptor(DDS_FIND_SCOPE_GLOBAL, participant, t.type_info, DDS_SECS(1), &desc);
  if (rc != DDS_RETCODE_OK) {
    t.report.missing = std::string("dds_create_topic_descriptor: ") + dds_strretcode(rc);
    return false;
  }
  const dds_entity_t topic = dds_create_topic(participant, desc, t.report.topic.c_str(), nullptr, nullptr);
  dds_delete_topic_descriptor(desc);
  if (topic < 0) {
    t.report.missing = std::string("dds_create_topic: ") + dds_strretcode(topic);
    return false;
  }
  t.reader = dds_create_reader(participant, topic, t.qos, nullptr);
  if (t.reader < 0) {
    t.report.missing = std::string("dds_create_reader: ") + dds_strretcode(t.reader);
    t.reader = 0;
    return false;
  }
  return true;
}

// The end of the value that begins at `at` in Cyclone's print of a sample: a {sequence or struct}, a "string"
// (printed as is: no quote inside) or a scalar.
std::size_t valueEnd(const std::string& s, std::size_t at) {
  if (at < s.size() && s[at] == '"') {
    const std::size_t close = s.find('"', at + 1);
    return close == std::string::npos ? s.size() : close + 1;  // a print cut short ends the value
  }
  if (at < s.size() && s[at] == '{') {
    std::size_t i = at + 1;
    while (i < s.size() && s[i] != '}') {
      i = valueEnd(s, i);
      if (i < s.size() && s[i] == ',') i++;
    }
    return i + 1;
  }
  while (at < s.size() && s[at] != ',' && s[at] != '}') at++;
  return at;
}

// The items of the sequence printed at s[at, end): one per value, but a quoted run, Cyclone's print of
// printable bytes, counts its length.
std::size_t items(const std::string& s, std::size_t at, std::size_t end) {
  std::size_t n = 0;
  for (std::size_t i = at + 1; i + 1 < end;) {
    const std::size_t next = valueEnd(s, i);
    n += s[i] == '"' ? next - i - 2 : 1;
    i = next < end && s[next] == ',' ? next + 1 : next;
  }
  return n;
}

// The top-level fields of Cyclone's print of a sample ("{80,80,{0,1,...},"paper",...}") as name=value, each
// sequence as [its item count].
std::string describe(const std::string& printed, const std::vector<std::string>& members) {
  std::string out;
  std::size_t field = 0;
  for (std::size_t i = 1; i < printed.size() && printed[i] != '}'; field++) {
    const std::size_t end = valueEnd(printed, i);
    if (field > 0) out += ' ';
    if (field < members.size()) {
      out += members[field];
    } else {  // more fields than the type object's members: numbered
      out += '?';
      out += std::to_string(field);
    }
    out += '=';
    if (printed[i] == '{') {
      out += '[';
      out += std::to_string(items(printed, i, end));
      out += ']';
    } else {
      out.append(printed, i, end - i);
    }
    i = end < printed.size() && printed[end] == ',' ? end + 1 : end;
  }
  return out;
}

}  // namespace

namespace {

// The writers of DCPSPublication on our topics: type name, type information and QoS, once per topic.
void takePublications(dds_entity_t publications, std::vector<Topic>& topics) {
  void* samples[16] = {};
  dds_sample_info_t infos[16];
  const dds_return_t n = dds_take(publications, samples, infos, 16, 16);
  for (dds_return_t i = 0; i < n; i++) {
    if (!infos[i].valid_data) continue;
    const auto* w = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
    for (Topic& t : topics) {
      if (t.report.topic != w->topic_name || !t.report.type_name.empty()) continue;
      t.report.type_name = w->type_name;
      const dds_typeinfo_t* info = nullptr;
      if (dds_builtintopic_get_endpoint_type_info(const_cast<dds_builtintopic_endpoint_t*>(w), &info) ==
              DDS_RETCODE_OK &&
          info != nullptr) {
        t.type_info = ddsi_typeinfo_dup(info);
        t.report.type_source = "type information";
      } else {
        t.report.missing = "its discovery data carries no XTypes type information Cyclone DDS can read";
      }
      t.qos = dds_create_qos();
      dds_reliability_kind_t reliability = DDS_RELIABILITY_BEST_EFFORT;
      dds_duration_t blocking = 0;
      dds_durability_kind_t durability = DDS_DURABILITY_VOLATILE;
      dds_qget_reliability(w->qos, &reliability, &blocking);
      dds_qget_durability(w->qos, &durability);
      dds_qset_reliability(t.qos, reliability, DDS_MSECS(100));
      dds_qset_durability(t.qos, durability);
    }
  }
  if (n > 0) dds_return_loan(publications, samples, n);
}

// One sample of the topic's reader, taken serialized and printed by Cyclone, into the report.
void takeSample(Topic& t, const std::string& second) {
  struct ddsi_serdata* data = nullptr;
  dds_sample_info_t info;
  while (dds_takecdr(t.reader, &data, 1, &info, DDS_ANY_STATE) == 1) {
    if (info.valid_data && (t.samples == 0 || t.report.topic == second)) {
      static std::string printed(4 << 20, '\0');
      ddsi_serdata_print(data, printed.data(), printed.size());
      const std::string sample = describe(printed.c_str(), t.report.members);
      if (t.samples++ == 0) {
        t.report.sample = sample;
      } else if (t.report.second.empty() && sample != t.report.sample) {
        t.report.second = sample;
      }
    }
    ddsi_serdata_unref(data);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const typeinfo::Options options = typeinfo::parseOptions(argc, argv, kProgram);
  const dds_entity_t participant =
      dds_create_participant(static_cast<dds_domainid_t>(options.domain), nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "%s: no participant on domain %d: %s\n", kProgram, options.domain,
                 dds_strretcode(participant));
    return 1;
  }
  const dds_entity_t publications =
      dds_create_reader(participant, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, nullptr);
  std::vector<Topic> topics;
  for (auto name : typeinfo::kTopics) {
    topics.emplace_back();
    topics.back().report.topic = name;
  }
  const auto deadline = std::chrono::steady_clock::now() + options.timeout;
  auto done = [&] {
    for (const Topic& t : topics)
      if (!typeinfo::complete(t.report, options)) return false;
    return true;
  };
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    takePublications(publications, topics);
    for (Topic& t : topics) {
      if (t.type_info != nullptr && t.report.members.empty()) resolveMembers(participant, t);
      if (!t.report.members.empty() && t.reader == 0) createReader(participant, t);
      if (t.reader != 0) takeSample(t, options.second);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::vector<typeinfo::TopicReport> reports;
  for (Topic& t : topics) {
    reports.push_back(t.report);
    if (t.type_info != nullptr) dds_free_typeinfo(t.type_info);
    if (t.qos != nullptr) dds_delete_qos(t.qos);
  }
  dds_delete(participant);
  return typeinfo::finish(reports, options, kProgram);
}
