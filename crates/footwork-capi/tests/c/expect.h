/* The check helpers the C tests share: each check prints one line, "ok" or "FAILED", and
 * counts into `checks` and `failures`, which the test prints and returns at the end. */
#ifndef FOOTWORK_TEST_EXPECT_H
#define FOOTWORK_TEST_EXPECT_H

#include <stdio.h>
#include <string.h>

#include "footwork.h"

static int checks = 0, failures = 0;

/* Expects `status` == `want` and, when `needle` is not NULL, the message to contain it. */
static void expect(FwWorld *world, const char *what, FwStatus status, FwStatus want,
                   const char *needle) {
  const char *message = fw_last_error(world);
  int ok = status == want && (needle == NULL || strstr(message, needle) != NULL);
  checks++;
  if (!ok) failures++;
  printf("%s %s: %s (%s)\n", ok ? "ok" : "FAILED", what, fw_status_name(status), message);
}

#endif
