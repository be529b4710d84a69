/*
 * walk.c: runs the built-in scenario walk_path through the footwork C library and prints
 * the final centre of mass, the footsteps taken, the gait (at 1 s and at the end) and the
 * state digest.
 *
 *   cargo build --release -p footwork-capi
 *   cc -std=c99 -Wall -Wextra -I crates/footwork-capi/include examples/c/walk.c \
 *      -L target/release -lfootwork -o target/walk
 *   LD_LIBRARY_PATH=target/release target/walk
 *
 * The digest equals the one the `footwork` command and the Rust API reach for the same
 * scenario (scripts/test-capi.sh compares them).
 */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>

#include "footwork.h"

/* Prints the failed call, its status and the world's message, and exits. */
static void check(FwWorld *world, FwStatus status, const char *what) {
  if (status != FW_STATUS_OK) {
    fprintf(stderr, "%s: %s: %s\n", what, fw_status_name(status), fw_last_error(world));
    fw_world_free(world);
    exit(1);
  }
}

int main(void) {
  FwWorld *world = NULL;
  if (fw_world_new(&world) != FW_STATUS_OK) {
    fprintf(stderr, "fw_world_new failed\n");
    return 1;
  }
  check(world, fw_world_load_builtin(world, "walk_path"), "load walk_path");

  /* Step the scenario's length, one second (100 steps) at a time, counting touchdowns. */
  uint64_t total = 0, done = 0;
  check(world, fw_world_scenario_steps(world, &total), "scenario steps");
  FwFootstepEvent events[64];
  size_t touchdowns = 0;
  FwCharacterFrame frame;
  size_t count = 0;
  const char *first_second_gait = "none";
  while (done < total) {
    uint64_t n = total - done < 100 ? total - done : 100;
    check(world, fw_world_step(world, n), "step");
    done += n;
    if (done == 100) {
      check(world, fw_world_frames(world, &frame, 1, &count), "frames");
      first_second_gait = fw_gait_name(frame.gait);
    }
    size_t got = 0;
    do {
      check(world, fw_world_drain_events(world, events, 64, &got), "events");
      for (size_t i = 0; i < got; i++) touchdowns += events[i].kind == FW_EVENT_KIND_TOUCHDOWN;
    } while (got == 64);
  }

  /* One character: its frame. */
  check(world, fw_world_frames(world, &frame, 1, &count), "frames");
  uint64_t digest = 0;
  check(world, fw_world_digest(world, &digest), "digest");

  printf("steps %" PRIu64 "\n", done);
  printf("com %.9f %.9f %.9f\n", frame.com_m.x, frame.com_m.y, frame.com_m.z);
  printf("touchdowns %zu goal_reached %u\n", touchdowns, frame.goal_reached);
  printf("gait at 1 s %s, at the end %s\n", first_second_gait, fw_gait_name(frame.gait));
  printf("digest %016" PRIx64 "\n", digest);
  fw_world_free(world);
  return 0;
}
