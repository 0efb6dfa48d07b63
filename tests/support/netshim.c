// SPDX-License-Identifier: Apache-2.0
// fbsched-netshim: an LD_PRELOAD shim over sendto/sendmsg/sendmmsg that impairs the UDP datagrams a
// process sends: a one-way delay, random loss, duplication and reordering. It stands in for netem,
// which this project's CI kernel lacks (docs/multi-host.md). tests/support/netns.sh sets it up;
// processes started with netns_exec get it through LD_PRELOAD and pass it on to their children.
//
// Configuration, read once from the environment at the first send (all optional):
//   FBSCHED_NETSHIM_DELAY_MS    one-way delay added to each impaired datagram (default 0)
//   FBSCHED_NETSHIM_JITTER_MS   uniform extra delay in [0, J) per datagram (default 0)
//   FBSCHED_NETSHIM_LOSS        probability 0..1 that a datagram is silently dropped (default 0)
//   FBSCHED_NETSHIM_DUP         probability 0..1 that a datagram is sent twice (default 0)
//   FBSCHED_NETSHIM_REORDER     probability 0..1 that a datagram is held REORDER_MS longer, so
//                               later ones overtake it (default 0)
//   FBSCHED_NETSHIM_REORDER_MS  the extra hold of a reordered datagram (default 2)
//   FBSCHED_NETSHIM_DEST        comma-separated IPv4 CIDRs a destination must be in to be impaired
//                               (default 0.0.0.0/0)
//   FBSCHED_NETSHIM_SKIP        comma-separated IPv4 CIDRs never impaired (default 127.0.0.0/8)
//   FBSCHED_NETSHIM_SEED        seed of the random draws (default: the pid)
//   FBSCHED_NETSHIM_STATS       a file to which counters are appended at exit
// Only datagram sockets with an explicit IPv4 destination are impaired; everything else passes
// straight through. A delayed datagram is copied and sent later by one worker thread through the
// same descriptor; the caller sees the full length as sent at once, as with a real network.
#define _GNU_SOURCE
#include <arpa/inet.h>
#include <dlfcn.h>
#include <errno.h>
#include <netinet/in.h>
#include <pthread.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

typedef ssize_t (*sendto_fn)(int, const void*, size_t, int, const struct sockaddr*, socklen_t);
typedef ssize_t (*sendmsg_fn)(int, const struct msghdr*, int);

struct cidr {
  uint32_t net, mask;
};

#define MAX_CIDRS 16

struct config {
  double delay_ns, jitter_ns, loss, dup, reorder, reorder_ns;
  struct cidr dest[MAX_CIDRS], skip[MAX_CIDRS];
  int ndest, nskip;
};

struct packet {
  struct packet* next;
  int64_t due_ns;
  uint64_t order;
  int fd;
  int flags;
  struct sockaddr_in to;
  size_t len;
  unsigned char data[];
};

static struct config cfg;
static int active;  // any impairment at all
static pthread_once_t once = PTHREAD_ONCE_INIT;
static pthread_mutex_t lock = PTHREAD_MUTEX_INITIALIZER;
static pthread_cond_t wake = PTHREAD_COND_INITIALIZER;
static struct packet* queue;  // sorted by (due_ns, order)
static uint64_t next_order;
static uint64_t rng_state;
static int worker_started;
static sendto_fn real_sendto;
static sendmsg_fn real_sendmsg;
static unsigned long n_seen, n_lost, n_dup, n_reordered, n_delayed;

static int64_t now_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static double env_double(const char* name, double fallback) {
  const char* v = getenv(name);
  if (v == NULL || *v == '\0') return fallback;
  char* end = NULL;
  double d = strtod(v, &end);
  if (end == v || *end != '\0' || d != d || d < 0) {
    fprintf(stderr, "fbsched-netshim: %s=%s: not a non-negative number; ignored\n", name, v);
    return fallback;
  }
  return d;
}

static int parse_cidrs(const char* name, const char* text, struct cidr* out) {
  int n = 0;
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", text);
  for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok != NULL && n < MAX_CIDRS;
       tok = strtok_r(NULL, ",", &save)) {
    char* slash = strchr(tok, '/');
    int bits = 32;
    if (slash != NULL) {
      *slash = '\0';
      bits = atoi(slash + 1);
    }
    struct in_addr a;
    if (inet_pton(AF_INET, tok, &a) != 1 || bits < 0 || bits > 32) {
      fprintf(stderr, "fbsched-netshim: %s: bad CIDR '%s'; ignored\n", name, tok);
      continue;
    }
    uint32_t mask = bits == 0 ? 0u : 0xffffffffu << (32 - bits);
    out[n].mask = mask;
    out[n].net = ntohl(a.s_addr) & mask;
    ++n;
  }
  return n;
}

static void write_stats(void) {
  const char* path = getenv("FBSCHED_NETSHIM_STATS");
  if (path == NULL || *path == '\0') return;
  FILE* f = fopen(path, "a");
  if (f == NULL) return;
  fprintf(f, "pid %d seen %lu lost %lu duplicated %lu reordered %lu delayed %lu\n", (int)getpid(),
          n_seen, n_lost, n_dup, n_reordered, n_delayed);
  fclose(f);
}

static void configure(void) {
  real_sendto = (sendto_fn)dlsym(RTLD_NEXT, "sendto");
  real_sendmsg = (sendmsg_fn)dlsym(RTLD_NEXT, "sendmsg");
  cfg.delay_ns = env_double("FBSCHED_NETSHIM_DELAY_MS", 0) * 1e6;
  cfg.jitter_ns = env_double("FBSCHED_NETSHIM_JITTER_MS", 0) * 1e6;
  cfg.loss = env_double("FBSCHED_NETSHIM_LOSS", 0);
  cfg.dup = env_double("FBSCHED_NETSHIM_DUP", 0);
  cfg.reorder = env_double("FBSCHED_NETSHIM_REORDER", 0);
  cfg.reorder_ns = env_double("FBSCHED_NETSHIM_REORDER_MS", 2) * 1e6;
  const char* dest = getenv("FBSCHED_NETSHIM_DEST");
  const char* skip = getenv("FBSCHED_NETSHIM_SKIP");
  cfg.ndest = parse_cidrs("FBSCHED_NETSHIM_DEST", dest && *dest ? dest : "0.0.0.0/0", cfg.dest);
  cfg.nskip = parse_cidrs("FBSCHED_NETSHIM_SKIP", skip && *skip ? skip : "127.0.0.0/8", cfg.skip);
  rng_state = (uint64_t)env_double("FBSCHED_NETSHIM_SEED", (double)getpid()) * 0x9e3779b97f4a7c15ULL +
              1;
  active = cfg.delay_ns > 0 || cfg.jitter_ns > 0 || cfg.loss > 0 || cfg.dup > 0 || cfg.reorder > 0;
  atexit(write_stats);
}

// xorshift64*: uniform in [0,1); called under the lock.
static double uniform(void) {
  rng_state ^= rng_state >> 12;
  rng_state ^= rng_state << 25;
  rng_state ^= rng_state >> 27;
  return (double)((rng_state * 0x2545F4914F6CDD1DULL) >> 11) / 9007199254740992.0;
}

static int in_list(uint32_t a, const struct cidr* list, int n) {
  for (int i = 0; i < n; ++i)
    if ((a & list[i].mask) == list[i].net) return 1;
  return 0;
}

static int impaired(int fd, const struct sockaddr* to, socklen_t tolen) {
  pthread_once(&once, configure);
  if (!active || to == NULL || tolen < (socklen_t)sizeof(struct sockaddr_in) ||
      to->sa_family != AF_INET)
    return 0;
  int type = 0;
  socklen_t len = sizeof type;
  if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM) return 0;
  uint32_t a = ntohl(((const struct sockaddr_in*)to)->sin_addr.s_addr);
  return in_list(a, cfg.dest, cfg.ndest) && !in_list(a, cfg.skip, cfg.nskip);
}

static void* worker(void* arg) {
  (void)arg;
  pthread_mutex_lock(&lock);
  for (;;) {
    while (queue == NULL) pthread_cond_wait(&wake, &lock);
    int64_t t = now_ns();
    if (queue->due_ns > t) {
      struct timespec until;
      clock_gettime(CLOCK_REALTIME, &until);
      int64_t ns = until.tv_nsec + (queue->due_ns - t);
      until.tv_sec += (time_t)(ns / 1000000000LL);
      until.tv_nsec = (long)(ns % 1000000000LL);
      pthread_cond_timedwait(&wake, &lock, &until);
      continue;
    }
    struct packet* p = queue;
    queue = p->next;
    pthread_mutex_unlock(&lock);
    real_sendto(p->fd, p->data, p->len, p->flags | MSG_DONTWAIT, (const struct sockaddr*)&p->to,
                sizeof p->to);
    free(p);
    pthread_mutex_lock(&lock);
  }
  return NULL;
}

static void enqueue_locked(int fd, int flags, const struct sockaddr_in* to, const unsigned char* data,
                           size_t len, int64_t due) {
  struct packet* p = malloc(sizeof *p + len);
  if (p == NULL) return;  // out of memory: the datagram is lost, as a congested link would
  p->fd = fd;
  p->flags = flags;
  p->to = *to;
  p->len = len;
  p->due_ns = due;
  p->order = next_order++;
  memcpy(p->data, data, len);
  struct packet** at = &queue;
  while (*at != NULL && (*at)->due_ns <= due) at = &(*at)->next;
  p->next = *at;
  *at = p;
  if (!worker_started) {
    pthread_t th;
    pthread_attr_t attr;
    pthread_attr_init(&attr);
    pthread_attr_setdetachstate(&attr, PTHREAD_CREATE_DETACHED);
    if (pthread_create(&th, &attr, worker, NULL) == 0) worker_started = 1;
    pthread_attr_destroy(&attr);
  }
  pthread_cond_signal(&wake);
}

// Impairs one datagram already gathered into `data`. Returns 0 when it was queued or dropped.
static void impair(int fd, int flags, const struct sockaddr* to, const unsigned char* data,
                   size_t len) {
  pthread_mutex_lock(&lock);
  ++n_seen;
  if (uniform() < cfg.loss) {
    ++n_lost;
    pthread_mutex_unlock(&lock);
    return;
  }
  int copies = uniform() < cfg.dup ? 2 : 1;
  if (copies == 2) ++n_dup;
  for (int i = 0; i < copies; ++i) {
    double extra = cfg.jitter_ns > 0 ? uniform() * cfg.jitter_ns : 0;
    if (uniform() < cfg.reorder) {
      extra += cfg.reorder_ns;
      ++n_reordered;
    }
    int64_t due = now_ns() + (int64_t)(cfg.delay_ns + extra);
    ++n_delayed;
    enqueue_locked(fd, flags, (const struct sockaddr_in*)to, data, len, due);
  }
  pthread_mutex_unlock(&lock);
}

ssize_t sendto(int fd, const void* buf, size_t len, int flags, const struct sockaddr* to,
               socklen_t tolen) {
  pthread_once(&once, configure);
  if (!impaired(fd, to, tolen)) return real_sendto(fd, buf, len, flags, to, tolen);
  impair(fd, flags, to, buf, len);
  return (ssize_t)len;
}

static ssize_t gather_and_impair(int fd, const struct msghdr* msg, int flags) {
  size_t total = 0;
  for (size_t i = 0; i < msg->msg_iovlen; ++i) total += msg->msg_iov[i].iov_len;
  unsigned char* data = malloc(total ? total : 1);
  if (data == NULL) {
    errno = ENOBUFS;
    return -1;
  }
  size_t off = 0;
  for (size_t i = 0; i < msg->msg_iovlen; ++i) {
    memcpy(data + off, msg->msg_iov[i].iov_base, msg->msg_iov[i].iov_len);
    off += msg->msg_iov[i].iov_len;
  }
  impair(fd, flags, (const struct sockaddr*)msg->msg_name, data, total);
  free(data);
  return (ssize_t)total;
}

ssize_t sendmsg(int fd, const struct msghdr* msg, int flags) {
  pthread_once(&once, configure);
  if (msg == NULL || !impaired(fd, (const struct sockaddr*)msg->msg_name, msg->msg_namelen))
    return real_sendmsg(fd, msg, flags);
  return gather_and_impair(fd, msg, flags);
}

int sendmmsg(int fd, struct mmsghdr* vec, unsigned int n, int flags) {
  pthread_once(&once, configure);
  unsigned int i = 0;
  for (; i < n; ++i) {
    const struct msghdr* m = &vec[i].msg_hdr;
    ssize_t r;
    if (impaired(fd, (const struct sockaddr*)m->msg_name, m->msg_namelen))
      r = gather_and_impair(fd, m, flags);
    else
      r = real_sendmsg(fd, m, flags);
    if (r < 0) return i > 0 ? (int)i : -1;
    vec[i].msg_len = (unsigned int)r;
  }
  return (int)i;
}
