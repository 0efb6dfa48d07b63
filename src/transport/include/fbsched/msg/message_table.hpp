// SPDX-License-Identifier: Apache-2.0
#pragma once
// fbsched's messages, each described once. Everything per-message in C++ is
// derived from these X-macro tables: the plain structs (messages.hpp), the
// field reflection (reflect.hpp), the IDL bound checks (src/transport/src/
// validate.cpp) and both vendors' converters (src/transport/fastdds|
// cyclonedds/convert.cpp).
//
// Why a table in C++ and not a generator reading the IDL: the structs carry
// C++-only facts the IDL cannot (default values, enum spellings, doc), and
// Fast DDS names fields as accessors, which only a macro can paste. The IDL
// stays the wire contract that both vendors' generators and other
// applications read; tests/transport/msg_table_test.cpp parses it and fails
// on any difference in constants, enumerators, structs, field order, types,
// bounds or keys, and the converters static_assert the generated types'
// field types and string bounds, so the two cannot drift silently.
//
// Columns:
//   FBSCHED_MSG_CONSTANTS(C):  C(cpp_name, idl_name, value)
//   FBSCHED_MSG_ENUMS(E):      E(Name); enumerators in FBSCHED_MSG_ENUM_<Name>(V): V(enumerator)
//   FBSCHED_MSG_STRUCTS(S):    S(Name), in declaration order (nested before use);
//     fields in FBSCHED_MSG_FIELDS_<Name>(F): F(role, type, name, bound, init)
//     role: key (an IDL @key) or data; bound: the IDL bound of a string or
//     sequence, 0 for anything else; init: the default member initialiser.
//
// Comments inside the tables are /* */ because a // comment would swallow the
// line continuation.

// clang-format off

#define FBSCHED_MSG_CONSTANTS(C)                                                \
  C(kMaxTasks,     MAX_TASKS,      16)  /* tasks per executor */                \
  C(kMaxState,     MAX_STATE,      8)   /* plant state dimension */             \
  C(kMaxSignals,   MAX_SIGNALS,    4)   /* plant outputs / actuator inputs */   \
  C(kMaxName,      MAX_NAME,       32)  /* identifier length, bytes */          \
  C(kMaxText,      MAX_TEXT,       256) /* message length, bytes */             \
  C(kMaxJobEvents, MAX_JOB_EVENTS, 256) /* job-log entries per JobEventBatch */ \
  C(kMaxTrace,     MAX_TRACE,      256) /* grid points per PlantTrace */

#define FBSCHED_MSG_ENUMS(E) \
  E(ComponentKind)           \
  E(ComponentState)          \
  E(TimeControlKind)

#define FBSCHED_MSG_ENUM_ComponentKind(V) \
  V(other) V(plant) V(executor) V(scheduler) V(logger) V(launcher)

#define FBSCHED_MSG_ENUM_ComponentState(V) \
  V(starting) V(ready) V(running) V(degraded) V(stopping) V(stopped) V(failed)

#define FBSCHED_MSG_ENUM_TimeControlKind(V)                            \
  V(run_start)  /* a run begins; horizon and run_id are valid */       \
  V(step)       /* virtual time has reached virtual_time */            \
  V(run_end)    /* the run finished normally */                        \
  V(run_abort)  /* the run stopped early; message says why */

#define FBSCHED_MSG_STRUCTS(S) \
  S(PlantSampleRequest)        \
  S(PlantOutput)               \
  S(ActuatorCommand)           \
  S(UtilisationReport)         \
  S(PeriodCommand)             \
  S(TrueExecutionTimes)        \
  S(TaskStatistics)            \
  S(JobStatistics)             \
  S(ComponentStatus)           \
  S(Heartbeat)                 \
  S(TimeControl)               \
  S(InvocationRecord)          \
  S(PlantTrace)                \
  S(JobEvent)                  \
  S(JobEventBatch)

/* Executor -> plant (lockstep): "give me loop loop_id's output at virtual_time". */
#define FBSCHED_MSG_FIELDS_PlantSampleRequest(F)                                         \
  F(key,  std::uint32_t, executor_id,   0, 0)                                            \
  F(key,  std::uint32_t, loop_id,       0, 0)                                            \
  F(data, std::uint64_t, seq,           0, 0)    /* per (executor, loop), from 1 */      \
  F(data, double,        virtual_time,  0, 0.0)  /* s */                                 \
  /* The plant answers only after applying the actuation with this seq (topics     */  \
  /* are not ordered with each other); 0 when none was sent yet.                    */  \
  F(data, std::uint64_t, actuation_seq, 0, 0)                                            \
  /* The loop's latest actuation, carried here instead of in an ActuatorCommand of */  \
  /* its own: one exchange per control job. carried_seq 0: none rides along.       */  \
  F(data, std::uint64_t,       carried_seq,  0,           0)                             \
  F(data, double,              carried_time, 0,           0.0)  /* s, when it takes effect */ \
  F(data, std::vector<double>, carried_u,    kMaxSignals, {})

/* Plant -> executor: state and measurement of one loop. */
#define FBSCHED_MSG_FIELDS_PlantOutput(F)                                                      \
  F(key,  std::uint32_t,       executor_id,  0,           0)                                   \
  F(key,  std::uint32_t,       loop_id,      0,           0)                                   \
  F(data, std::uint64_t,       request_seq,  0,           0)    /* lockstep: the seq answered; real time: 0 */ \
  F(data, double,              virtual_time, 0,           0.0)  /* s, the time the output refers to */ \
  F(data, std::vector<double>, state,        kMaxState,   {})   /* x */                        \
  F(data, std::vector<double>, output,       kMaxSignals, {})   /* y */                        \
  F(data, std::int64_t,        wall_ns,      0,           0)    /* sender's steady clock */

/* Executor -> plant: the control signal a job wrote at its completion. */
#define FBSCHED_MSG_FIELDS_ActuatorCommand(F)                                                  \
  F(key,  std::uint32_t,       executor_id,  0,           0)                                   \
  F(key,  std::uint32_t,       loop_id,      0,           0)                                   \
  F(data, std::uint64_t,       seq,          0,           0)    /* job number of the control task, from 1 */ \
  F(data, double,              virtual_time, 0,           0.0)  /* s, when the actuation takes effect */ \
  F(data, std::vector<double>, u,            kMaxSignals, {})                                  \
  F(data, std::int64_t,        wall_ns,      0,           0)

/* Executor -> scheduler, once per FS invocation j. */
#define FBSCHED_MSG_FIELDS_UtilisationReport(F)                                                \
  F(key,  std::uint32_t,       executor_id,          0,         0)                             \
  F(data, std::uint64_t,       seq,                  0,         0)    /* j, from 1 */          \
  F(data, double,              virtual_time,         0,         0.0)  /* s */                  \
  F(data, double,              measured_utilisation, 0,         0.0)  /* U-hat, clipped to [0, 1] */ \
  F(data, std::vector<double>, periods,              kMaxTasks, {})   /* current control periods, s */ \
  F(data, std::int64_t,        wall_ns,              0,         0)    /* sender's clock, echoed in PeriodCommand */ \
  /* The kernel's measurements (feedback-feedforward, elastic, fcu): mean execution time of each */ \
  /* control task's jobs completed since the previous report, s (0: none completed). */ \
  F(data, std::vector<double>, exec_times,           kMaxTasks, {})                            \
  /* Nominal utilisation of the non-control tasks in their current mode (its mode changes, fed forward). */ \
  F(data, double,              load_utilisation,     0,         0.0)

/* Scheduler -> executor: the answer to report seq. */
#define FBSCHED_MSG_FIELDS_PeriodCommand(F)                                                    \
  F(key,  std::uint32_t,       executor_id,    0,         0)                                   \
  F(data, std::uint64_t,       seq,            0,         0)    /* equals the report's seq */  \
  F(data, std::vector<double>, periods,        kMaxTasks, {})   /* new control periods, s */   \
  F(data, double,              eta,            0,         1.0)  /* scale factor the policy chose */ \
  F(data, std::int64_t,        report_wall_ns, 0,         0)    /* echo of UtilisationReport::wall_ns */ \
  F(data, std::int64_t,        wall_ns,        0,         0)    /* when the command was sent */ \
  F(data, std::string,         policy,         kMaxName,  {})   /* e.g. "ffs" */ \
  F(data, std::string,         scheduler_id,   kMaxName,  {})   /* the sender's component id */

/* Executor -> ideal scheduler only: what a real system cannot measure. */
#define FBSCHED_MSG_FIELDS_TrueExecutionTimes(F)                                               \
  F(key,  std::uint32_t,       executor_id,        0,         0)                               \
  F(data, std::uint64_t,       seq,                0,         0)    /* the j of the report it belongs to */ \
  F(data, double,              virtual_time,       0,         0.0)                             \
  F(data, std::vector<double>, execution_times,    kMaxTasks, {})   /* c_i of the control tasks, s */ \
  F(data, double,              others_utilisation, 0,         0.0)  /* U_others */

#define FBSCHED_MSG_FIELDS_TaskStatistics(F)                                                   \
  F(data, std::uint32_t, task_id,   0,        0)                                               \
  F(data, std::string,   name,      kMaxName, {})                                              \
  F(data, std::uint64_t, released,  0,        0)                                               \
  F(data, std::uint64_t, completed, 0,        0)                                               \
  F(data, std::uint64_t, missed,    0,        0)  /* deadline misses */

/* Executor -> logger: cumulative job counts since the run started. */
#define FBSCHED_MSG_FIELDS_JobStatistics(F)                                                    \
  F(key,  std::uint32_t,               executor_id,   0,         0)                            \
  F(data, std::uint64_t,               seq,           0,         0)                            \
  F(data, double,                      virtual_time,  0,         0.0)                          \
  F(data, std::vector<TaskStatistics>, tasks,         kMaxTasks, {})                           \
  F(data, double,                      busy_fraction, 0,         0.0)  /* busy time / elapsed since the last sample */

/* Every component, on each state change. */
#define FBSCHED_MSG_FIELDS_ComponentStatus(F)                                                  \
  F(key,  std::string,    component_id, kMaxName, {})                                          \
  F(data, ComponentKind,  kind,         0,        ComponentKind::other)                        \
  F(data, ComponentState, state,        0,        ComponentState::starting)                    \
  F(data, double,         virtual_time, 0,        0.0)                                         \
  F(data, std::int64_t,   wall_ns,      0,        0)                                           \
  F(data, std::string,    message,      kMaxText, {})

/* Every component, periodically: proof of life. */
#define FBSCHED_MSG_FIELDS_Heartbeat(F)                                                        \
  F(key,  std::string,   component_id, kMaxName, {})                                           \
  F(data, ComponentKind, kind,         0,        ComponentKind::other)                         \
  F(data, std::uint64_t, count,        0,        0)                                            \
  F(data, double,        virtual_time, 0,        0.0)                                          \
  F(data, std::int64_t,  wall_ns,      0,        0)

/* Executor -> everyone (lockstep): the executor owns virtual time. */
#define FBSCHED_MSG_FIELDS_TimeControl(F)                                                      \
  F(key,  std::uint32_t,   executor_id,       0,        0)                                     \
  F(data, TimeControlKind, kind,              0,        TimeControlKind::step)                 \
  F(data, std::uint64_t,   seq,               0,        0)                                     \
  F(data, double,          virtual_time,      0,        0.0)                                   \
  F(data, double,          horizon,           0,        0.0)  /* s, the run's end time */      \
  F(data, std::string,     run_id,            kMaxName, {})                                    \
  F(data, std::int64_t,    wall_ns,           0,        0)                                     \
  F(data, std::string,     message,           kMaxText, {})                                    \
  F(data, std::uint64_t,   invocations,       0,        0)  /* run_end: InvocationRecord samples sent */ \
  F(data, std::uint64_t,   job_events,        0,        0)  /* run_end: JobEvent entries sent in all batches */ \
  F(data, std::uint64_t,   rejected_commands, 0,        0)  /* run_end: commands the executor refused */ \
  F(data, std::uint64_t,   foreign_commands,  0,        0)  /* run_end: commands for another executor id, ignored */ \
  F(data, double,          speed,             0,        0.0)  /* run_start: virtual s per wall s; 0 lockstep */ \
  F(data, std::uint32_t,   verdict,           0,        0)  /* run_end: 0 valid, 1 degraded, 2 diverged; message says why */ \
  F(data, double,          verdict_at,        0,        0.0)  /* run_end: virtual time of the first problem, s */

/* Executor -> logger: one FS invocation as the executor decided it. */
#define FBSCHED_MSG_FIELDS_InvocationRecord(F)                                                 \
  F(key,  std::uint32_t,       executor_id,          0,         0)                             \
  F(data, std::uint64_t,       seq,                  0,         0)    /* j, from 0 */          \
  F(data, std::int64_t,        t_ns,                 0,         0)    /* virtual time, ns */   \
  F(data, double,              measured_utilisation, 0,         0.0)                           \
  F(data, double,              actual_utilisation,   0,         0.0)  /* NaN at j = 0 */       \
  F(data, std::uint32_t,       outcome,              0,         0)    /* 0 applied, 1 no answer, 2 rejected (both: fallback) */ \
  F(data, std::vector<double>, periods,              kMaxTasks, {})   /* in force afterwards, s */ \
  F(data, std::int64_t,        applied_ns,           0,         -1)   /* when they took effect */ \
  F(data, std::string,         commanded_by,         kMaxName,  {})   /* scheduler_id of the command applied */

/* Plant -> logger: one loop's output on the metrics grid, in blocks. */
#define FBSCHED_MSG_FIELDS_PlantTrace(F)                                                       \
  F(key,  std::uint32_t,       executor_id, 0,         0)                                      \
  F(key,  std::uint32_t,       loop_id,     0,         0)                                      \
  F(data, std::uint64_t,       first,       0,         0)    /* grid index of outputs[0] */    \
  F(data, double,              grid_period, 0,         0.0)  /* s */                           \
  F(data, std::vector<double>, outputs,     kMaxTrace, {})

/* One entry of the virtual CPU's job log. */
#define FBSCHED_MSG_FIELDS_JobEvent(F)                                                         \
  F(data, std::int64_t,  t_ns, 0, 0)                                                           \
  F(data, std::uint32_t, task, 0, 0)  /* kernel task index (FS last) */                        \
  F(data, std::uint64_t, job,  0, 0)                                                           \
  F(data, std::uint32_t, kind, 0, 0)  /* kernel::EventKind */

/* Executor -> logger: the job log, in batches, after the run. */
#define FBSCHED_MSG_FIELDS_JobEventBatch(F)                                                    \
  F(key,  std::uint32_t,         executor_id, 0,             0)                                \
  F(data, std::uint64_t,         seq,         0,             0)   /* batch number, from 0 */   \
  F(data, std::vector<JobEvent>, events,      kMaxJobEvents, {})

// clang-format on
