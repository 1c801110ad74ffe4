/* The importer-side fmi2CallbackLogger of the test harness. It is C because the logger is
   variadic, which stable Rust cannot define. It formats the message exactly as an importer
   would (so a stray '%' in a message sent without "%s" would show up) and hands it to Rust. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

extern void fmi2_harness_record(void *environment, unsigned int status, const char *category,
                                const char *message);

void fmi2_harness_logger(void *environment, const char *instance_name, unsigned int status,
                         const char *category, const char *format, ...) {
  (void)instance_name;
  va_list args;
  va_start(args, format);
  int length = vsnprintf(NULL, 0, format, args);
  va_end(args);
  if (length < 0) {
    fmi2_harness_record(environment, status, category, "<unformattable message>");
    return;
  }
  char *buffer = malloc((size_t)length + 1);
  if (!buffer) return;
  va_start(args, format);
  vsnprintf(buffer, (size_t)length + 1, format, args);
  va_end(args);
  fmi2_harness_record(environment, status, category, buffer);
  free(buffer);
}
