// SPDX-License-Identifier: Apache-2.0
#pragma once
// The wire type behind each domain struct, and fbsched's topic names.

#include <fbsched/msg/messages.hpp>
#include <string_view>

namespace fbsched::transport {

/// One entry per IDL struct that can be a topic type.
enum class TypeId {
  plant_sample_request,
  plant_output,
  actuator_command,
  utilisation_report,
  period_command,
  true_execution_times,
  job_statistics,
  component_status,
  heartbeat,
  time_control,
  invocation_record,
  job_event_batch,
  plant_trace
};

/// Maps a domain struct to its IDL type; specialised below for each message.
template <class T>
struct TopicType;

#define FBSCHED_TOPIC_TYPE(T, id)                                      \
  template <>                                                          \
  struct TopicType<msg::T> {                                           \
    static constexpr TypeId type_id = TypeId::id;                      \
    static constexpr std::string_view type_name = "fbsched::msg::" #T; \
  }
FBSCHED_TOPIC_TYPE(PlantSampleRequest, plant_sample_request);
FBSCHED_TOPIC_TYPE(PlantOutput, plant_output);
FBSCHED_TOPIC_TYPE(ActuatorCommand, actuator_command);
FBSCHED_TOPIC_TYPE(UtilisationReport, utilisation_report);
FBSCHED_TOPIC_TYPE(PeriodCommand, period_command);
FBSCHED_TOPIC_TYPE(TrueExecutionTimes, true_execution_times);
FBSCHED_TOPIC_TYPE(JobStatistics, job_statistics);
FBSCHED_TOPIC_TYPE(ComponentStatus, component_status);
FBSCHED_TOPIC_TYPE(Heartbeat, heartbeat);
FBSCHED_TOPIC_TYPE(TimeControl, time_control);
FBSCHED_TOPIC_TYPE(InvocationRecord, invocation_record);
FBSCHED_TOPIC_TYPE(JobEventBatch, job_event_batch);
FBSCHED_TOPIC_TYPE(PlantTrace, plant_trace);
#undef FBSCHED_TOPIC_TYPE

template <class T>
concept Message = requires {
  TopicType<T>::type_id;
};

/// fbsched's topics (docs/topics.md). Their QoS comes from QosLibrary::for_topic.
namespace topics {
inline constexpr std::string_view plant_sample_request = "fbsched/plant_sample_request";
inline constexpr std::string_view plant_output = "fbsched/plant_output";
inline constexpr std::string_view actuator_command = "fbsched/actuator_command";
inline constexpr std::string_view utilisation_report = "fbsched/utilisation_report";
inline constexpr std::string_view period_command = "fbsched/period_command";
inline constexpr std::string_view true_execution_times = "fbsched/true_execution_times";
inline constexpr std::string_view job_statistics = "fbsched/job_statistics";
inline constexpr std::string_view component_status = "fbsched/component_status";
inline constexpr std::string_view heartbeat = "fbsched/heartbeat";
inline constexpr std::string_view time_control = "fbsched/time_control";
// The logger's inputs in lockstep: everything a run's traces are made of.
inline constexpr std::string_view plant_trace = "fbsched/plant_trace";  ///< PlantTrace blocks
inline constexpr std::string_view invocation_record = "fbsched/invocation_record";
inline constexpr std::string_view job_events = "fbsched/job_events";
}  // namespace topics

}  // namespace fbsched::transport
