/*
 * rig.c: an engine's own skeleton through the C library. The engine here holds footwork's
 * skeleton (its joint names, parents and rest offsets, read from the library): bound as a
 * rig, its per-frame local rotations must be footwork's own pose (within 1e-6, rounding of
 * the rig's forward kinematics) over a walk; then bad rigs (a NULL name, a parent after its
 * child, a NaN, a zero scale, a non-unit rotation, a foot missing) and a character without
 * a rig get FW_STATUS_* codes and messages naming what is wrong. Built and run by
 * scripts/test-capi.sh. Prints one line per check and "rig.c: N checks, M failed".
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "footwork.h"

#define MAX_JOINTS 64
#define ROTATION_TOLERANCE 1e-6

#include "expect.h"

static void expect_true(const char *what, int ok) {
  checks++;
  if (!ok) failures++;
  printf("%s %s\n", ok ? "ok" : "FAILED", what);
}

/* Distance between two quaternions up to sign. */
static double quat_distance(FwQuat a, FwQuat b) {
  double d = 0, s = 0;
  d += (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) + (a.z - b.z) * (a.z - b.z) +
       (a.w - b.w) * (a.w - b.w);
  s += (a.x + b.x) * (a.x + b.x) + (a.y + b.y) * (a.y + b.y) + (a.z + b.z) * (a.z + b.z) +
       (a.w + b.w) * (a.w + b.w);
  return sqrt(d < s ? d : s);
}

int main(void) {
  FwWorld *world = NULL;
  expect(NULL, "new", fw_world_new(&world), FW_STATUS_OK, NULL);
  expect(world, "load walk_path", fw_world_load_builtin(world, "walk_path"), FW_STATUS_OK, "");

  /* The engine's skeleton: footwork's, as the library describes it, at rest. */
  size_t n = 0, count = 0;
  int32_t parents[MAX_JOINTS];
  char names[MAX_JOINTS][32];
  FwJointPose rest[MAX_JOINTS];
  FwRigJoint joints[MAX_JOINTS];
  expect(world, "joint count", fw_character_joint_count(world, 0, &n), FW_STATUS_OK, NULL);
  if (n > MAX_JOINTS) n = MAX_JOINTS;
  fw_character_joint_parents(world, 0, parents, MAX_JOINTS, &count);
  fw_character_pose(world, 0, rest, MAX_JOINTS, &count);
  for (size_t j = 0; j < n; j++) {
    size_t len = 0;
    fw_character_joint_name(world, 0, (uint32_t)j, names[j], sizeof names[j], &len);
    joints[j].name = names[j];
    joints[j].parent = parents[j];
    joints[j].translation = rest[j].local_translation_m;
    joints[j].rotation = (FwQuat){0, 0, 0, 1};
    joints[j].scale = 1.0;
  }

  FwQuat rotations[MAX_JOINTS];
  FwVec3 hips;
  uint32_t hips_joint = 99;
  expect(world, "no rig bound yet",
         fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, &hips),
         FW_STATUS_RIG, "no rig");
  expect(world, "bind the engine's skeleton", fw_character_bind_rig(world, 0, joints, n, NULL),
         FW_STATUS_OK, NULL);
  /* The rig's pose history starts at its binding; posed at this step as the character's was
     above, the two histories see the same frames. */
  expect(world, "rig pose at the binding",
         fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, &hips),
         FW_STATUS_OK, NULL);

  double worst = 0;
  for (int frame = 0; frame < 40; frame++) {
    fw_world_step(world, 10);
    FwJointPose pose[MAX_JOINTS];
    fw_character_pose(world, 0, pose, MAX_JOINTS, &count);
    FwStatus s =
        fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, &hips);
    if (s != FW_STATUS_OK || count != n) {
      expect(world, "rig pose", s, FW_STATUS_OK, NULL);
      break;
    }
    for (size_t j = 0; j < n; j++) {
      double d = quat_distance(rotations[j], pose[j].local_rotation);
      if (d > worst) worst = d;
    }
    double dx = hips.x - pose[0].local_translation_m.x, dy = hips.y - pose[0].local_translation_m.y,
           dz = hips.z - pose[0].local_translation_m.z;
    double e = sqrt(dx * dx + dy * dy + dz * dz);
    if (e > worst) worst = e;
  }
  printf("worst difference from footwork's pose over 4 s of walking: %.3g\n", worst);
  expect_true("the rig's local rotations and hips are footwork's pose",
              worst < ROTATION_TOLERANCE && hips_joint == 0);

  /* Too small a buffer: the count only. */
  count = 0;
  expect(world, "buffer too small",
         fw_character_rig_pose(world, 0, rotations, 3, &count, &hips_joint, &hips),
         FW_STATUS_BUFFER_TOO_SMALL, "needed");
  expect_true("the count is written", count == n);
  expect(world, "NULL out_hips_translation",
         fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, NULL),
         FW_STATUS_NULL_POINTER, "out_hips_translation");
  expect(world, "unknown character", fw_character_bind_rig(world, 7, joints, n, NULL),
         FW_STATUS_UNKNOWN_ID, "id 7");
  expect(world, "NULL joints", fw_character_bind_rig(world, 0, NULL, n, NULL),
         FW_STATUS_NULL_POINTER, "joints");
  expect(world, "no joints", fw_character_bind_rig(world, 0, joints, 0, NULL),
         FW_STATUS_INVALID_ARGUMENT, "joint_count");

  FwRigJoint bad[MAX_JOINTS];
  memcpy(bad, joints, sizeof bad);
  bad[3].name = NULL;
  expect(world, "NULL name", fw_character_bind_rig(world, 0, bad, n, NULL),
         FW_STATUS_NULL_POINTER, "joints[3].name");
  memcpy(bad, joints, sizeof bad);
  bad[0].parent = 4;
  expect(world, "a parent after its child", fw_character_bind_rig(world, 0, bad, n, NULL),
         FW_STATUS_RIG, "before its parent");
  memcpy(bad, joints, sizeof bad);
  bad[2].parent = -5;
  expect(world, "a negative parent", fw_character_bind_rig(world, 0, bad, n, NULL),
         FW_STATUS_INVALID_ARGUMENT, "joints[2].parent");
  memcpy(bad, joints, sizeof bad);
  bad[5].translation.y = NAN;
  expect(world, "NaN translation", fw_character_bind_rig(world, 0, bad, n, NULL), FW_STATUS_RIG,
         names[5]);
  memcpy(bad, joints, sizeof bad);
  bad[6].scale = 0.0;
  expect(world, "zero scale", fw_character_bind_rig(world, 0, bad, n, NULL), FW_STATUS_RIG,
         names[6]);
  memcpy(bad, joints, sizeof bad);
  bad[1].rotation = (FwQuat){0, 0, 0, 3};
  expect(world, "non-unit rotation", fw_character_bind_rig(world, 0, bad, n, NULL),
         FW_STATUS_RIG, "unit quaternion");
  /* A foot missing: the joint renamed to something no convention knows. */
  memcpy(bad, joints, sizeof bad);
  for (size_t j = 0; j < n; j++) {
    if (strcmp(names[j], "LeftFoot") == 0) bad[j].name = "gadget";
  }
  expect(world, "a foot missing", fw_character_bind_rig(world, 0, bad, n, NULL), FW_STATUS_RIG,
         "LeftFoot");
  expect(world, "a bone map naming a missing joint",
         fw_character_bind_rig(world, 0, joints, n, "[bones]\nHips = \"nope\"\n"),
         FW_STATUS_RIG, "nope");
  /* The failures left the bound rig in place. */
  expect(world, "the rig still poses",
         fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, &hips),
         FW_STATUS_OK, NULL);
  expect_true("FW_STATUS_RIG has its name", strcmp(fw_status_name(FW_STATUS_RIG), "FW_STATUS_RIG") == 0);
  expect(world, "unbind", fw_character_unbind_rig(world, 0), FW_STATUS_OK, NULL);
  expect(world, "no rig after unbinding",
         fw_character_rig_pose(world, 0, rotations, MAX_JOINTS, &count, &hips_joint, &hips),
         FW_STATUS_RIG, "no rig");

  fw_world_free(world);
  printf("rig.c: %d checks, %d failed\n", checks, failures);
  return failures == 0 ? 0 : 1;
}
