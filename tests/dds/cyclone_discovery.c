/* Independent reader of ros_discovery_info (rmw_dds_common/msg/ParticipantEntitiesInfo) on
 * Cyclone DDS's C API, the way a ROS 2 graph cache builds `ros2 node list`: the latest
 * ParticipantEntitiesInfo of every participant gives its nodes and their reader / writer gids;
 * the DCPSPublication / DCPSSubscription builtin topics map each gid to a DDS topic.
 * Types come from Cyclone's idlc on the rosidl IDL (GID_SIZE 16: Jazzy's Gid; 24: a copy with
 * Humble's uint8[24]), so this shares no code with pronk's encoder.
 *
 * Usage: cyclone_discovery TIMEOUT_S NODE...   (NODE fully qualified, e.g. /pronk/sim)
 * Waits until every NODE is announced and each of its gids is a discovered endpoint, then prints
 *   node /pronk/sim
 *     writer rt/pronk/joint_states pronk_msgs::msg::dds_::JointState_
 *     reader ...
 * for every announced node (endpoints sorted) and exits 0; exit 1 at the timeout. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfo.h"

#ifndef GID_SIZE
#error GID_SIZE must be 16 or 24
#endif

#define MAX_PARTS 32
#define MAX_NODES 64
#define MAX_EPS 1024
#define MAX_GIDS 256

typedef struct {
  char name[520];
  int n_r, n_w;
  unsigned char r[MAX_GIDS][16], w[MAX_GIDS][16];
} node_t;

typedef struct {
  unsigned char gid[GID_SIZE];
  int n_nodes;
  node_t* nodes;
} part_t;

typedef struct {
  unsigned char guid[16];
  char topic[300];
  char type[300];
  int alive;
} ep_t;

static part_t parts[MAX_PARTS];
static int n_parts = 0;
static ep_t eps[MAX_EPS];
static int n_eps = 0;

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void store_info(const rmw_dds_common_msg_ParticipantEntitiesInfo* m) {
  int i;
  for (i = 0; i < n_parts; ++i)
    if (memcmp(parts[i].gid, m->gid.data, GID_SIZE) == 0) break;
  if (i == n_parts) {
    if (n_parts == MAX_PARTS) return;
    ++n_parts;
    memcpy(parts[i].gid, m->gid.data, GID_SIZE);
    parts[i].nodes = calloc(MAX_NODES, sizeof(*parts[i].nodes));
  }
  part_t* p = &parts[i];
  p->n_nodes = 0;
  for (uint32_t k = 0; k < m->node_entities_info_seq._length && p->n_nodes < MAX_NODES; ++k) {
    const rmw_dds_common_msg_NodeEntitiesInfo* n = &m->node_entities_info_seq._buffer[k];
    node_t* dst = &p->nodes[p->n_nodes++];
    const char* ns = n->node_namespace;
    snprintf(dst->name, sizeof dst->name, "%s/%s", strcmp(ns, "/") == 0 ? "" : ns, n->node_name);
    dst->n_r = dst->n_w = 0;
    for (uint32_t j = 0; j < n->reader_gid_seq._length && dst->n_r < MAX_GIDS; ++j)
      memcpy(dst->r[dst->n_r++], n->reader_gid_seq._buffer[j].data, 16);
    for (uint32_t j = 0; j < n->writer_gid_seq._length && dst->n_w < MAX_GIDS; ++j)
      memcpy(dst->w[dst->n_w++], n->writer_gid_seq._buffer[j].data, 16);
  }
}

static void store_endpoint(const dds_builtintopic_endpoint_t* e, int alive) {
  int i;
  for (i = 0; i < n_eps; ++i)
    if (memcmp(eps[i].guid, e->key.v, 16) == 0) break;
  if (i == n_eps) {
    if (n_eps == MAX_EPS) return;
    ++n_eps;
    memcpy(eps[i].guid, e->key.v, 16);
  }
  if (e->topic_name) snprintf(eps[i].topic, sizeof eps[i].topic, "%s", e->topic_name);
  if (e->type_name) snprintf(eps[i].type, sizeof eps[i].type, "%s", e->type_name);
  eps[i].alive = alive;
}

static const ep_t* find_ep(const unsigned char* guid) {
  for (int i = 0; i < n_eps; ++i)
    if (eps[i].alive && memcmp(eps[i].guid, guid, 16) == 0) return &eps[i];
  return NULL;
}

/* 1 when the node named `fq` is announced and every gid of it is a discovered endpoint. */
static int node_complete(const char* fq) {
  for (int i = 0; i < n_parts; ++i)
    for (int k = 0; k < parts[i].n_nodes; ++k) {
      if (strcmp(parts[i].nodes[k].name, fq) != 0) continue;
      for (int j = 0; j < parts[i].nodes[k].n_r; ++j)
        if (!find_ep(parts[i].nodes[k].r[j])) return 0;
      for (int j = 0; j < parts[i].nodes[k].n_w; ++j)
        if (!find_ep(parts[i].nodes[k].w[j])) return 0;
      return 1;
    }
  return 0;
}

static int cmp_str(const void* a, const void* b) {
  return strcmp(*(const char* const*)a, *(const char* const*)b);
}

static void print_report(void) {
  for (int i = 0; i < n_parts; ++i) {
    printf("participant");
    for (int b = 0; b < 16; ++b) printf("%s%02x", b == 12 ? "|" : "", parts[i].gid[b]);
    printf(" gid_size %d\n", GID_SIZE);
    for (int k = 0; k < parts[i].n_nodes; ++k) {
      printf("node %s\n", parts[i].nodes[k].name);
      char* lines[2 * MAX_GIDS];
      int n = 0;
      for (int pass = 0; pass < 2; ++pass) {
        const int cnt = pass == 0 ? parts[i].nodes[k].n_w : parts[i].nodes[k].n_r;
        for (int j = 0; j < cnt; ++j) {
          const unsigned char* g = pass == 0 ? parts[i].nodes[k].w[j] : parts[i].nodes[k].r[j];
          const ep_t* e = find_ep(g);
          lines[n] = malloc(700);
          snprintf(lines[n], 700, "  %s %s %s", pass == 0 ? "writer" : "reader", e ? e->topic : "?",
                   e ? e->type : "(not discovered)");
          ++n;
        }
      }
      qsort(lines, (size_t)n, sizeof lines[0], cmp_str);
      for (int j = 0; j < n; ++j) {
        printf("%s\n", lines[j]);
        free(lines[j]);
      }
    }
  }
}

int main(int argc, char** argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: cyclone_discovery TIMEOUT_S NODE...\n");
    return 2;
  }
  const double timeout_s = atof(argv[1]);
  const char* env = getenv("ROS_DOMAIN_ID");
  const dds_domainid_t domain = (env && *env) ? (dds_domainid_t)atoi(env) : 0;
  dds_entity_t pp = dds_create_participant(domain, NULL, NULL);
  if (pp < 0) {
    fprintf(stderr, "cyclone_discovery: participant: %s\n", dds_strretcode(-pp));
    return 1;
  }
  dds_topic_descriptor_t desc = rmw_dds_common_msg_ParticipantEntitiesInfo_desc;
  desc.m_typename = "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_";
  dds_entity_t topic = dds_create_topic(pp, &desc, "ros_discovery_info", NULL, NULL);
  /* rmw's reader: reliable, transient local, keep all (keyless topic, one writer per process) */
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  dds_entity_t info_rd = topic < 0 ? topic : dds_create_reader(pp, topic, qos, NULL);
  dds_delete_qos(qos);
  dds_entity_t pub_rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSPUBLICATION, NULL, NULL);
  dds_entity_t sub_rd = dds_create_reader(pp, DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, NULL, NULL);
  if (info_rd < 0 || pub_rd < 0 || sub_rd < 0) {
    fprintf(stderr, "cyclone_discovery: readers: %s\n",
            dds_strretcode(-(info_rd < 0  ? info_rd
                             : pub_rd < 0 ? pub_rd
                                          : sub_rd)));
    return 1;
  }
  const double t0 = now_s();
  double complete_since = -1.0;
  unsigned long infos = 0;
  while (now_s() - t0 < timeout_s) {
    void* s[16] = {NULL};
    dds_sample_info_t si[16];
    dds_return_t n = dds_take(info_rd, s, si, 16, 16);
    for (int i = 0; i < n; ++i)
      if (si[i].valid_data) {
        store_info((const rmw_dds_common_msg_ParticipantEntitiesInfo*)s[i]);
        ++infos;
        complete_since = -1.0;
      }
    if (n > 0) dds_return_loan(info_rd, s, n);
    for (int r = 0; r < 2; ++r) {
      const dds_entity_t rd = r == 0 ? pub_rd : sub_rd;
      void* b[32] = {NULL};
      dds_sample_info_t bi[32];
      const dds_return_t m = dds_take(rd, b, bi, 32, 32);
      for (int i = 0; i < m; ++i)
        store_endpoint((const dds_builtintopic_endpoint_t*)b[i],
                       bi[i].valid_data && bi[i].instance_state == DDS_IST_ALIVE);
      if (m > 0) dds_return_loan(rd, b, m);
    }
    int all = 1;
    for (int a = 2; a < argc; ++a) all = all && node_complete(argv[a]);
    if (all) {
      /* settled: no new announcement for 300 ms (a process may still be adding endpoints) */
      if (complete_since < 0) complete_since = now_s();
      if (now_s() - complete_since > 0.3) {
        print_report();
        printf("cyclone_discovery: %lu ros_discovery_info samples, all %d nodes found\n", infos,
               argc - 2);
        dds_delete(pp);
        return 0;
      }
    } else {
      complete_since = -1.0;
    }
    dds_sleepfor(DDS_MSECS(10));
  }
  print_report();
  fprintf(stderr,
          "cyclone_discovery: %lu ros_discovery_info samples; not all nodes found within %.1f s\n",
          infos, timeout_s);
  dds_delete(pp);
  return 1;
}
