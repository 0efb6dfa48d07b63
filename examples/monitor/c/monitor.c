// SPDX-License-Identifier: Apache-2.0
// A minimal outside monitor of an fbsched run, in C on Cyclone DDS: it
// subscribes to every fbsched topic with the QoS of docs/topics.md, counts the
// samples of each, learns the end of the run from fbsched/time_control and
// prints the counts. Types come from idl/fbsched_msg.idl through idlc; nothing
// else of fbsched is used ("Integrate with fbsched" in docs/topics.md).
//
// usage: fbsched-monitor-c [--domain N] [--run-id ID] [--timeout S] [--linger S] [--late]
//   --domain   DDS domain of the run (default: FBSCHED_DDS_DOMAIN, else 0)
//   --run-id   the run's id: read in its partition fbsched.run.ID (default:
//              FBSCHED_RUN_ID, else the pattern fbsched.run.*, any run on the domain)
//   --timeout  give up after S wall seconds without a run end (default 120)
//   --linger   after the run end, wait up to S seconds for the last trace
//              samples and the components' final states (default 5)
//   --late     joined after the start: check only what is durable (run
//              start, statuses), not the volatile streams' totals
// Keep the traffic on loopback as fbsched does: CYCLONEDDS_URI=file://<fbsched>/
// deploy/dds/cyclonedds-loopback.xml. Exit 0: the run ended and every
// announced sample arrived; 1: something is missing (said on stderr); 2: usage.
#include <dds/dds.h>
#include <errno.h>
#include <inttypes.h>
#include <signal.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fbsched_msg.h"

enum profile { LOCKSTEP, REPORT, COMMAND, TRACE, STATUS, HEARTBEAT, RUN_CONTROL };

enum { MAX_COMPONENTS = 64, MAX_LOOPS = 64, BATCH = 64 };

// One plant loop's trace: complete when it covers the run's horizon.
struct loop_trace {
  uint32_t executor_id, loop_id;
  uint64_t points;
  double grid_period;
};

struct component {
  char id[fbsched_msg_MAX_NAME + 1];
  uint64_t statuses;
  uint64_t heartbeats;
  fbsched_msg_ComponentState last;
};

static struct {
  struct component components[MAX_COMPONENTS];
  size_t n_components;
  bool started, ended;
  fbsched_msg_TimeControl start, end;
  uint64_t job_event_entries, trace_points;
  // Reports and commands are keep-last 1 at the writer: a reader is sure to get
  // the newest one of each executor, not every one (docs/topics.md).
  uint64_t newest_report, newest_command, newest_batch;
  struct loop_trace loops[MAX_LOOPS];
  size_t n_loops;
} run;

struct topic {
  const char* name;
  const dds_topic_descriptor_t* desc;
  enum profile profile;
  void (*on_sample)(const void* sample, uint64_t* probes);
  dds_entity_t reader;
  uint64_t samples, probes;
};

static struct component* component(const char* id) {
  for (size_t i = 0; i < run.n_components; ++i)
    if (strcmp(run.components[i].id, id) == 0) return &run.components[i];
  if (run.n_components == MAX_COMPONENTS) return NULL;
  struct component* c = &run.components[run.n_components++];
  memset(c, 0, sizeof *c);
  snprintf(c->id, sizeof c->id, "%s", id);
  c->last = fbsched_msg_STATE_STARTING;
  return c;
}

// Start-up probes carry seq 0 (lockstep handshakes; resent until answered, so
// their number varies): counted apart from the run's samples.
static void on_request(const void* s, uint64_t* probes) {
  *probes += ((const fbsched_msg_PlantSampleRequest*)s)->seq == 0;
}
static void on_output(const void* s, uint64_t* probes) {
  *probes += ((const fbsched_msg_PlantOutput*)s)->request_seq == 0;
}
static void on_actuation(const void* s, uint64_t* probes) {
  *probes += ((const fbsched_msg_ActuatorCommand*)s)->seq == 0;
}
static void on_report(const void* s, uint64_t* probes) {
  const uint64_t seq = ((const fbsched_msg_UtilisationReport*)s)->seq;
  *probes += seq == 0;
  if (seq > run.newest_report) run.newest_report = seq;
}
static void on_command(const void* s, uint64_t* probes) {
  const uint64_t seq = ((const fbsched_msg_PeriodCommand*)s)->seq;
  *probes += seq == 0;
  if (seq > run.newest_command) run.newest_command = seq;
}
// Trace primers carry seq (plant_trace: first) 2^64 - 1: one per trace writer before its
// first sample, so that no reader starts the stream after its first samples (docs/topics.md).
// Counted as probes too.
#define PRIMER_SEQ UINT64_MAX
static void on_invocation(const void* s, uint64_t* probes) {
  *probes += ((const fbsched_msg_InvocationRecord*)s)->seq == PRIMER_SEQ;
}
static void on_window(const void* s, uint64_t* probes) {
  *probes += ((const fbsched_msg_JobStatistics*)s)->seq == PRIMER_SEQ;
}
static void on_job_events(const void* s, uint64_t* probes) {
  const fbsched_msg_JobEventBatch* b = s;
  if (b->seq == PRIMER_SEQ) {
    ++*probes;
    return;
  }
  run.job_event_entries += b->events._length;
  if (b->seq > run.newest_batch) run.newest_batch = b->seq;
}
static void on_plant_trace(const void* s, uint64_t* probes) {
  const fbsched_msg_PlantTrace* t = s;
  if (t->first == PRIMER_SEQ) {
    ++*probes;
    return;
  }
  run.trace_points += t->outputs._length;
  size_t i = 0;
  while (i < run.n_loops &&
         (run.loops[i].executor_id != t->executor_id || run.loops[i].loop_id != t->loop_id))
    ++i;
  if (i == MAX_LOOPS) return;
  if (i == run.n_loops) {
    run.n_loops++;
    run.loops[i] = (struct loop_trace){t->executor_id, t->loop_id, 0, t->grid_period};
  }
  run.loops[i].points += t->outputs._length;
}
static void on_status(const void* s, uint64_t* probes) {
  (void)probes;
  const fbsched_msg_ComponentStatus* st = s;
  struct component* c = component(st->component_id);
  if (c) {
    c->statuses++;
    c->last = st->state;
  }
}
static void on_heartbeat(const void* s, uint64_t* probes) {
  (void)probes;
  struct component* c = component(((const fbsched_msg_Heartbeat*)s)->component_id);
  if (c) c->heartbeats++;
}
static void on_time(const void* s, uint64_t* probes) {
  (void)probes;
  const fbsched_msg_TimeControl* tc = s;
  if (tc->kind == fbsched_msg_TIME_RUN_START) {
    run.started = true;
    run.start = *tc;
    printf("monitor: run '%s' started by executor %" PRIu32 ": horizon %g s, speed %g\n",
           tc->run_id, tc->executor_id, tc->horizon, tc->speed);
  } else if (tc->kind == fbsched_msg_TIME_RUN_END || tc->kind == fbsched_msg_TIME_RUN_ABORT) {
    run.ended = true;
    run.end = *tc;
    printf("monitor: run '%s' %s at %g s: verdict %" PRIu32 ", %" PRIu64 " invocations, %" PRIu64
           " job events announced\n",
           tc->run_id, tc->kind == fbsched_msg_TIME_RUN_END ? "ended" : "aborted", tc->virtual_time,
           tc->verdict, tc->invocations, tc->job_events);
  }
  fflush(stdout);
}

static struct topic topics[] = {
    {"fbsched/plant_sample_request", &fbsched_msg_PlantSampleRequest_desc, LOCKSTEP, on_request, 0,
     0, 0},
    {"fbsched/plant_output", &fbsched_msg_PlantOutput_desc, LOCKSTEP, on_output, 0, 0, 0},
    {"fbsched/actuator_command", &fbsched_msg_ActuatorCommand_desc, LOCKSTEP, on_actuation, 0, 0,
     0},
    {"fbsched/utilisation_report", &fbsched_msg_UtilisationReport_desc, REPORT, on_report, 0, 0, 0},
    {"fbsched/period_command", &fbsched_msg_PeriodCommand_desc, COMMAND, on_command, 0, 0, 0},
    {"fbsched/true_execution_times", &fbsched_msg_TrueExecutionTimes_desc, REPORT, NULL, 0, 0, 0},
    {"fbsched/job_statistics", &fbsched_msg_JobStatistics_desc, TRACE, on_window, 0, 0, 0},
    {"fbsched/invocation_record", &fbsched_msg_InvocationRecord_desc, TRACE, on_invocation, 0, 0,
     0},
    {"fbsched/job_events", &fbsched_msg_JobEventBatch_desc, TRACE, on_job_events, 0, 0, 0},
    {"fbsched/plant_trace", &fbsched_msg_PlantTrace_desc, TRACE, on_plant_trace, 0, 0, 0},
    {"fbsched/component_status", &fbsched_msg_ComponentStatus_desc, STATUS, on_status, 0, 0, 0},
    {"fbsched/heartbeat", &fbsched_msg_Heartbeat_desc, HEARTBEAT, on_heartbeat, 0, 0, 0},
    {"fbsched/time_control", &fbsched_msg_TimeControl_desc, RUN_CONTROL, on_time, 0, 0, 0},
};
enum { N_TOPICS = sizeof topics / sizeof topics[0] };

// The reader side of each profile of deploy/qos/fbsched-qos.yaml. Reliability,
// durability, deadline and liveliness are what a writer is matched on; the
// history is the monitor's own choice: keep-all, so that a counting reader
// never overwrites a sample it has not taken yet.
static dds_qos_t* reader_qos(enum profile p) {
  dds_qos_t* q = dds_create_qos();
  const bool best_effort = p == HEARTBEAT;
  dds_qset_reliability(q, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE,
                       DDS_SECS(1));
  const bool durable = p == REPORT || p == COMMAND || p == STATUS || p == RUN_CONTROL;
  dds_qset_durability(q, durable ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  if (p == HEARTBEAT) dds_qset_deadline(q, DDS_SECS(1));
  if (p == REPORT || p == COMMAND || p == HEARTBEAT)
    dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));
  // Commands are written with exclusive ownership (a strength per scheduler): a
  // shared reader would not match. It gets the owner's (strongest live) commands.
  if (p == COMMAND) dds_qset_ownership(q, DDS_OWNERSHIP_EXCLUSIVE);
  return q;
}

static const char* state_name(fbsched_msg_ComponentState s) {
  static const char* const names[] = {"starting", "ready",   "running", "degraded",
                                      "stopping", "stopped", "failed"};
  return (unsigned)s < sizeof names / sizeof names[0] ? names[s] : "unknown";
}

static volatile sig_atomic_t stop;
static void on_signal(int sig) {
  (void)sig;
  stop = 1;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static bool parse_number(const char* opt, const char* text, double lo, double hi, double* out) {
  char* end = NULL;
  errno = 0;
  const double v = text ? strtod(text, &end) : 0.0;
  if (!text || errno != 0 || end == text || *end != '\0' || !(v >= lo && v <= hi)) {
    fprintf(stderr, "fbsched-monitor-c: %s: '%s' is not a number in %g..%g\n", opt,
            text ? text : "", lo, hi);
    return false;
  }
  *out = v;
  return true;
}

static const struct topic* find_topic(const char* name) {
  for (size_t i = 0; i < N_TOPICS; ++i)
    if (strcmp(topics[i].name, name) == 0) return &topics[i];
  return NULL;
}

// Every component seen has said it stopped (or failed): nothing more will come.
static bool components_final(void) {
  if (run.n_components == 0) return false;
  for (size_t i = 0; i < run.n_components; ++i)
    if (run.components[i].last != fbsched_msg_STATE_STOPPED &&
        run.components[i].last != fbsched_msg_STATE_FAILED)
      return false;
  return true;
}

// The executor announces at the run end how many invocation records and job
// events it sent: the volatile trace streams are complete when those arrived.
// The plant's grid trace of each loop is complete when it covers the horizon
// (one point per grid period from t = 0).
static bool traces_complete(void) {
  const struct topic* inv = find_topic("fbsched/invocation_record");
  if (!run.ended || inv->samples - inv->probes != run.end.invocations ||
      run.job_event_entries != run.end.job_events || run.n_loops == 0)
    return false;
  for (size_t i = 0; i < run.n_loops; ++i) {
    const double want =
        run.loops[i].grid_period > 0
            ? (double)(int64_t)(run.end.virtual_time / run.loops[i].grid_period + 0.5)
            : 0;
    if ((double)run.loops[i].points < want) return false;
  }
  return true;
}

int main(int argc, char** argv) {
  double domain = 0, timeout = 120, linger = 5;
  bool late = false;
  const char* env = getenv("FBSCHED_DDS_DOMAIN");
  if (env && *env && !parse_number("FBSCHED_DDS_DOMAIN", env, 0, 232, &domain)) return 2;
  const char* run_id = getenv("FBSCHED_RUN_ID");
  if (run_id && !*run_id) run_id = NULL;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const char* v = i + 1 < argc ? argv[i + 1] : NULL;
    if (strcmp(a, "--domain") == 0) {
      if (!parse_number(a, v, 0, 232, &domain)) return 2;
      ++i;
    } else if (strcmp(a, "--run-id") == 0) {
      if (!v || !*v || strlen(v) > 32) {
        fprintf(stderr, "fbsched-monitor-c: --run-id: expected an id of 1-32 characters\n");
        return 2;
      }
      run_id = v;
      ++i;
    } else if (strcmp(a, "--timeout") == 0) {
      if (!parse_number(a, v, 0.1, 86400, &timeout)) return 2;
      ++i;
    } else if (strcmp(a, "--linger") == 0) {
      if (!parse_number(a, v, 0, 3600, &linger)) return 2;
      ++i;
    } else if (strcmp(a, "--late") == 0) {
      late = true;
    } else {
      fprintf(stderr,
              "fbsched-monitor-c: unknown argument '%s'\n"
              "usage: fbsched-monitor-c [--domain N] [--run-id ID] [--timeout S] [--linger S] "
              "[--late]\n",
              a);
      return 2;
    }
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  const dds_entity_t participant = dds_create_participant((dds_domainid_t)domain, NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "fbsched-monitor-c: domain %g: %s\n", domain, dds_strretcode(participant));
    return 1;
  }
  // Every endpoint of an fbsched run is in the partition fbsched.run.<run id>
  // (docs/topics.md): read there, or in every run's with the pattern.
  char partition[64];
  snprintf(partition, sizeof partition, "fbsched.run.%s", run_id ? run_id : "*");
  dds_qos_t* sq = dds_create_qos();
  dds_qset_partition1(sq, partition);
  const dds_entity_t subscriber = dds_create_subscriber(participant, sq, NULL);
  dds_delete_qos(sq);
  if (subscriber < 0) {
    fprintf(stderr, "fbsched-monitor-c: partition %s: %s\n", partition, dds_strretcode(subscriber));
    dds_delete(participant);
    return 1;
  }
  for (size_t i = 0; i < N_TOPICS; ++i) {
    const dds_entity_t topic =
        dds_create_topic(participant, topics[i].desc, topics[i].name, NULL, NULL);
    dds_qos_t* q = reader_qos(topics[i].profile);
    topics[i].reader = topic < 0 ? topic : dds_create_reader(subscriber, topic, q, NULL);
    dds_delete_qos(q);
    if (topics[i].reader < 0) {
      fprintf(stderr, "fbsched-monitor-c: %s: %s\n", topics[i].name,
              dds_strretcode(topics[i].reader));
      dds_delete(participant);
      return 1;
    }
  }
  printf("monitor: listening on domain %g, partition %s, to %d topics\n", domain, partition,
         (int)N_TOPICS);
  fflush(stdout);

  const double t0 = now_s();
  double ended_at = 0;
  while (!stop) {
    for (size_t i = 0; i < N_TOPICS; ++i) {
      void* samples[BATCH] = {NULL};
      dds_sample_info_t infos[BATCH];
      const int32_t n = dds_take(topics[i].reader, samples, infos, BATCH, BATCH);
      for (int32_t k = 0; k < n; ++k) {
        if (!infos[k].valid_data) continue;
        topics[i].samples++;
        if (topics[i].on_sample) topics[i].on_sample(samples[k], &topics[i].probes);
      }
      if (n > 0) dds_return_loan(topics[i].reader, samples, n);
    }
    const double t = now_s();
    if (run.ended && ended_at == 0) ended_at = t;
    if (ended_at != 0 && (late || traces_complete()) && components_final()) break;
    if (ended_at != 0 && t - ended_at > linger) break;
    if (ended_at == 0 && t - t0 > timeout) break;
    dds_sleepfor(DDS_MSECS(5));
  }

  for (size_t i = 0; i < N_TOPICS; ++i)
    printf("topic %s samples %" PRIu64 " probes %" PRIu64 "\n", topics[i].name, topics[i].samples,
           topics[i].probes);
  printf("entries fbsched/job_events %" PRIu64 "\n", run.job_event_entries);
  printf("entries fbsched/plant_trace %" PRIu64 "\n", run.trace_points);
  printf("newest fbsched/utilisation_report %" PRIu64 "\n", run.newest_report);
  printf("newest fbsched/period_command %" PRIu64 "\n", run.newest_command);
  printf("newest fbsched/job_events %" PRIu64 "\n", run.newest_batch);
  for (size_t i = 0; i < run.n_components; ++i)
    printf("component %s statuses %" PRIu64 " heartbeats %" PRIu64 " last %s\n",
           run.components[i].id, run.components[i].statuses, run.components[i].heartbeats,
           state_name(run.components[i].last));
  dds_delete(participant);

  int rc = 0;
  if (!run.started) {
    fprintf(stderr, "fbsched-monitor-c: no run start received on fbsched/time_control\n");
    rc = 1;
  }
  if (!run.ended) {
    fprintf(stderr, "fbsched-monitor-c: no run end received on fbsched/time_control within %g s\n",
            timeout);
    rc = 1;
  } else if (!late && !traces_complete()) {
    fprintf(stderr,
            "fbsched-monitor-c: incomplete: %" PRIu64 " of %" PRIu64 " invocation records, %" PRIu64
            " of %" PRIu64 " job events, %" PRIu64 " plant trace points of %zu loops\n",
            find_topic("fbsched/invocation_record")->samples -
                find_topic("fbsched/invocation_record")->probes,
            run.end.invocations, run.job_event_entries, run.end.job_events, run.trace_points,
            run.n_loops);
    rc = 1;
  }
  return rc;
}
