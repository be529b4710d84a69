/*
 * governed.c: a game reads why its character goes slower than asked. The built-in stairs'
 * climber is asked for 2 m/s; on the flight fw_character_governed reports FW_LIMIT_STAIRS,
 * a limit at most one tread per swing (0.3 m per the character's swing duration) and below
 * 1 m/s, and a governed speed within it; the same character on the flat before the flight,
 * asked for 1 m/s, is held back by nothing once it has reached it. Built and run by
 * scripts/test-capi.sh against the shared library. Prints one line per check and
 * "governed.c: N checks, M failed"; exits 1 if any failed.
 */
#include <stdio.h>

#include "footwork.h"

#include "expect.h"

/* The built-in stairs' flight: from z = 2 m, five treads of 0.3 m up (scenarios/stairs.toml). */
#define FLIGHT_START_Z_M 2.0
#define TREAD_M 0.3
#define TREADS_UP 5

static void check(int ok, const char *what) {
  checks++;
  if (!ok) failures++;
  printf("%s %s\n", ok ? "ok" : "FAILED", what);
}

/* Character 0's CoM z, m. */
static double com_z(FwWorld *world) {
  FwCharacterFrame frame;
  size_t count = 0;
  fw_world_frames(world, &frame, 1, &count);
  return frame.com_m.z;
}

int main(void) {
  FwWorld *world = NULL;
  expect(NULL, "new", fw_world_new(&world), FW_STATUS_OK, NULL);
  expect(world, "load stairs", fw_world_load_builtin(world, "stairs"), FW_STATUS_OK, "");
  FwGoverned governed;

  /* On the flat before the flight at 1 m/s: the command's own speed once reached. */
  expect(world, "walk at 1 m/s", fw_character_walk_velocity(world, 0, 0.0, 1.0), FW_STATUS_OK,
         NULL);
  int steps = 0;
  do {
    fw_world_step(world, 1);
    fw_character_governed(world, 0, &governed);
  } while (governed.limited_by != FW_LIMIT_NONE && ++steps < 300);
  printf("flat, 1 m/s asked: %.3f m/s, limit %.3f m/s, limited by %s, z %.2f m\n",
         governed.speed_mps, governed.speed_limit_mps, fw_limit_name(governed.limited_by),
         com_z(world));
  check(governed.limited_by == FW_LIMIT_NONE && com_z(world) < FLIGHT_START_Z_M,
        "1 m/s on the flat is the command's speed before the stairs");
  check(governed.speed_mps > 1.0 - 1e-9 && governed.speed_mps < 1.0 + 1e-9,
        "the governed speed is the commanded 1 m/s");

  /* Up the flight at 2 m/s asked. */
  expect(world, "walk at 2 m/s", fw_character_walk_velocity(world, 0, 0.0, 2.0), FW_STATUS_OK,
         NULL);
  FwStatus stepped = FW_STATUS_OK;
  for (steps = 0; steps < 1500 && stepped == FW_STATUS_OK &&
                  com_z(world) < FLIGHT_START_Z_M + TREAD_M;
       steps++) {
    stepped = fw_world_step(world, 1);
  }
  expect(world, "steps to the flight", stepped, FW_STATUS_OK, NULL);
  expect(world, "governed", fw_character_governed(world, 0, &governed), FW_STATUS_OK, NULL);
  double swing_s = 0.0;
  expect(world, "swing duration",
         fw_character_get_param(world, 0, "swing_duration_s", &swing_s), FW_STATUS_OK,
         NULL);
  double tread_per_swing_mps = TREAD_M / swing_s;
  printf("stairs, 2 m/s asked: limited by %s (%.2f m/s), asked of the gait %.3f m/s, "
         "one tread per swing %.3f m/s, z %.2f m\n",
         fw_limit_name(governed.limited_by), governed.speed_limit_mps, governed.speed_mps,
         tread_per_swing_mps, com_z(world));
  check(com_z(world) < FLIGHT_START_Z_M + TREADS_UP * TREAD_M, "on the flight");
  check(governed.limited_by == FW_LIMIT_STAIRS, "limited by stairs");
  check(governed.speed_limit_mps < 1.0 && governed.speed_limit_mps <= tread_per_swing_mps &&
            governed.speed_limit_mps > 0.8 * tread_per_swing_mps,
        "the limit is below 1 m/s, a fraction of one tread per swing");
  check(governed.speed_mps <= governed.speed_limit_mps + 1e-9, "the speed within the limit");

  fw_world_free(world);
  printf("governed.c: %d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
