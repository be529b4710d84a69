/*
 * errors.c: bad input through the C library gets a status code and a message, never a
 * crash: NULL pointers, unknown ids, too-small buffers, NaN, invalid UTF-8, a broken
 * scenario. Built and run by scripts/test-capi.sh (linked against the static library).
 * Prints one line per check and "errors.c: N checks, M failed"; exits 1 if any failed.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footwork.h"

#include "expect.h"

int main(void) {
  FwWorld *world = NULL;
  expect(NULL, "new with NULL out", fw_world_new(NULL), FW_STATUS_NULL_POINTER, NULL);
  expect(NULL, "new", fw_world_new(&world), FW_STATUS_OK, NULL);
  expect(world, "load walk_path", fw_world_load_builtin(world, "walk_path"), FW_STATUS_OK, "");
  uint64_t before = 0, after = 0;
  fw_world_digest(world, &before);

  expect(NULL, "step a NULL world", fw_world_step(NULL, 1), FW_STATUS_NULL_POINTER,
         "world is NULL");
  expect(world, "NULL out_digest", fw_world_digest(world, NULL), FW_STATUS_NULL_POINTER,
         "out_digest");
  expect(world, "NULL scenario name", fw_world_load_builtin(world, NULL),
         FW_STATUS_NULL_POINTER, "name");
  expect(world, "unknown built-in", fw_world_load_builtin(world, "no_such"),
         FW_STATUS_SCENARIO, "walk_path");
  const char bad_utf8[] = {(char)0xff, 0};
  expect(world, "invalid UTF-8", fw_world_load_builtin(world, bad_utf8),
         FW_STATUS_INVALID_UTF8, "UTF-8");
  expect(world, "broken TOML",
         fw_world_load_toml(world, "schema_version = 1\nduration_s = -1.0\n", "bad.toml"),
         FW_STATUS_SCENARIO, "bad.toml:");
  expect(world, "unknown character", fw_character_stand(world, 5), FW_STATUS_UNKNOWN_ID,
         "id 5");
  expect(world, "NaN velocity", fw_character_walk_velocity(world, 0, NAN, 0.0),
         FW_STATUS_INVALID_ARGUMENT, "velocity_mps.x");
  FwVec3 nan_force = {0.0, NAN, 0.0}, origin = {0.0, 0.0, 0.0};
  expect(world, "NaN push", fw_character_push(world, 0, nan_force, 0.1, origin),
         FW_STATUS_INVALID_ARGUMENT, "force");
  expect(world, "infinite heading", fw_character_face(world, 0, INFINITY),
         FW_STATUS_INVALID_ARGUMENT, "heading");
  double xz[2] = {1.0, NAN};
  expect(world, "NaN waypoint", fw_character_walk_path(world, 0, xz, 1, 1.0),
         FW_STATUS_INVALID_ARGUMENT, "waypoints[0].z");
  expect(world, "NULL waypoints", fw_character_walk_path(world, 0, NULL, 1, 1.0),
         FW_STATUS_NULL_POINTER, "xz");

  const char *names[2] = {"mass_kg", "mass_kgg"};
  double values[2] = {70.0, NAN};
  uint32_t id = 0;
  expect(world, "unknown parameter name", fw_world_add_character(world, NULL, names + 1, values, 1, &id),
         FW_STATUS_INVALID_ARGUMENT, "mass_kgg");
  expect(world, "NaN parameter", fw_world_add_character(world, NULL, names, values + 1, 1, &id),
         FW_STATUS_INVALID_ARGUMENT, "mass_kg");
  expect(world, "NULL parameter names", fw_world_add_character(world, NULL, NULL, values, 1, &id),
         FW_STATUS_NULL_POINTER, "param_names");

  FwJointPose joints[3];
  size_t count = 0;
  expect(world, "small pose buffer", fw_character_pose(world, 0, joints, 3, &count),
         FW_STATUS_BUFFER_TOO_SMALL, "needed");
  checks++;
  if (count <= 3) failures++;
  printf("%s joint count reported: %zu\n", count > 3 ? "ok" : "FAILED", count);
  char name[4];
  size_t len = 0;
  expect(world, "small name buffer", fw_character_joint_name(world, 0, 0, name, 2, &len),
         FW_STATUS_BUFFER_TOO_SMALL, "bytes");
  expect(world, "unknown joint", fw_character_joint_name(world, 0, 999, name, 4, &len),
         FW_STATUS_UNKNOWN_ID, "joint");
  expect(world, "NULL out_governed", fw_character_governed(world, 0, NULL),
         FW_STATUS_NULL_POINTER, "out_governed");
  FwGoverned governed;
  expect(world, "governed of an unknown character", fw_character_governed(world, 5, &governed),
         FW_STATUS_UNKNOWN_ID, "id 5");
  FwCharacterFrame frame;
  expect(world, "NULL frame buffer with capacity", fw_world_frames(world, NULL, 1, &count),
         FW_STATUS_NULL_POINTER, "out");
  FwTerrainPiece piece = {99, {0}, NULL, 0};
  expect(world, "unknown terrain kind", fw_world_load_empty(world, NULL, &piece, 1),
         FW_STATUS_INVALID_ARGUMENT, "terrain[0].kind");
  FwWorldDesc desc = {0.5, 9.8};
  expect(world, "time step out of range", fw_world_load_empty(world, &desc, NULL, 0),
         FW_STATUS_INVALID_ARGUMENT, "dt_s");

  /* None of it changed the world; a good call clears the message. */
  fw_world_digest(world, &after);
  checks++;
  if (after != before) failures++;
  printf("%s world unchanged by the failures\n", after == before ? "ok" : "FAILED");
  expect(world, "frames after it all", fw_world_frames(world, &frame, 1, &count), FW_STATUS_OK,
         NULL);
  int cleared = strcmp(fw_last_error(world), "") == 0;
  checks++;
  if (!cleared) failures++;
  printf("%s a success clears the message\n", cleared ? "ok" : "FAILED");
  fw_world_free(world);
  fw_world_free(NULL);
  printf("errors.c: %d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
