/*
 * game_loop.c: the loop a game runs around the footwork C library. Frames arrive at a
 * variable rate (here a made-up sequence between 7 and 40 ms); the simulation advances in
 * fixed 10 ms steps (100 Hz) from an accumulator, and each frame draws the full-body pose
 * interpolated between the last two steps by the fraction of a step left in the
 * accumulator, so motion is smooth whatever the frame rate and the simulation stays
 * deterministic (Glenn Fiedler, "Fix Your Timestep!").
 *
 *   cargo build --release -p footwork-capi
 *   cc -std=c99 -Wall -Wextra -I crates/footwork-capi/include examples/c/game_loop.c \
 *      -L target/release -lfootwork -lm -o target/game_loop
 *   LD_LIBRARY_PATH=target/release target/game_loop
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "footwork.h"

#define MAX_JOINTS 64

static void check(FwWorld *world, FwStatus status, const char *what) {
  if (status != FW_STATUS_OK) {
    fprintf(stderr, "%s: %s: %s\n", what, fw_status_name(status), fw_last_error(world));
    exit(1);
  }
}

/* Linear interpolation of two points. */
static FwVec3 lerp3(FwVec3 a, FwVec3 b, double t) {
  FwVec3 r = {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t, a.z + (b.z - a.z) * t};
  return r;
}

/* Normalised linear interpolation of two unit quaternions along the shorter arc (close to
 * slerp for the small rotation of one 10 ms step). */
static FwQuat nlerp(FwQuat a, FwQuat b, double t) {
  double dot = a.x * b.x + a.y * b.y + a.z * b.z + a.w * b.w;
  double s = dot < 0.0 ? -1.0 : 1.0;
  FwQuat r = {a.x + (s * b.x - a.x) * t, a.y + (s * b.y - a.y) * t, a.z + (s * b.z - a.z) * t,
              a.w + (s * b.w - a.w) * t};
  double n = sqrt(r.x * r.x + r.y * r.y + r.z * r.z + r.w * r.w);
  r.x /= n, r.y /= n, r.z /= n, r.w /= n;
  return r;
}

int main(void) {
  FwWorld *world = NULL;
  if (fw_world_new(&world) != FW_STATUS_OK) return 1;
  check(world, fw_world_load_builtin(world, "walk_path"), "load");
  double dt = 0.0;
  check(world, fw_world_time(world, NULL, &dt), "time");

  /* The last two poses of character 0: previous and current step. */
  static FwJointPose previous[MAX_JOINTS], current[MAX_JOINTS], drawn[MAX_JOINTS];
  size_t joints = 0;
  check(world, fw_character_pose(world, 0, current, MAX_JOINTS, &joints), "pose");
  memcpy(previous, current, sizeof current);

  double accumulator = 0.0, clock_s = 0.0;
  unsigned seed = 12345, steps = 0, frames = 0;
  while (clock_s < 5.0) {
    /* A frame of 7 to 40 ms, from a small linear congruential generator (repeatable). */
    seed = seed * 1103515245u + 12345u;
    double frame_s = 0.007 + 0.033 * (double)((seed >> 16) & 0x7fff) / 32767.0;
    clock_s += frame_s;
    frames++;
    /* Never run more than a quarter second of steps in one frame (a stall, a breakpoint). */
    accumulator += frame_s < 0.25 ? frame_s : 0.25;
    while (accumulator >= dt) {
      memcpy(previous, current, sizeof current);
      check(world, fw_world_step(world, 1), "step");
      check(world, fw_character_pose(world, 0, current, MAX_JOINTS, &joints), "pose");
      accumulator -= dt;
      steps++;
    }
    /* Draw: the pose a fraction alpha of the way from the previous step to the current. */
    double alpha = accumulator / dt;
    for (size_t j = 0; j < joints; j++) {
      drawn[j].world_translation_m =
          lerp3(previous[j].world_translation_m, current[j].world_translation_m, alpha);
      drawn[j].world_rotation = nlerp(previous[j].world_rotation, current[j].world_rotation, alpha);
    }
    if (frames % 40 == 0) {
      printf("frame %3u  t %.3f s  steps %3u  alpha %.2f  root %.3f %.3f %.3f\n", frames,
             clock_s, steps, alpha, drawn[0].world_translation_m.x,
             drawn[0].world_translation_m.y, drawn[0].world_translation_m.z);
    }
  }
  double sim_s = 0.0;
  check(world, fw_world_time(world, &sim_s, NULL), "time");
  printf("%u frames, %u steps: simulated %.2f s of %.2f s of frames (%zu joints)\n", frames,
         steps, sim_s, clock_s, joints);
  fw_world_free(world);
  /* No frame stalled, so the simulation trails the clock by exactly what is left in the
   * accumulator (less than one step), up to the rounding of a few hundred additions. */
  return fabs(clock_s - sim_s - accumulator) < 1e-9 && accumulator < dt ? 0 : 1;
}
