// Test plugin (tests/usr/test_usr.cpp): writes every contact event the DEM delivers to
// contacts.txt, one line per event: kind wall i_id j_id overlap max_overlap previous_max_overlap.
#include <cstdio>
#include <string>

#include "usr/tribofix_usr.h"

extern "C" void tfx_usr_contact_des(tfx_context* ctx, const tfx_contact_event* events, size_t count) {
  const std::string path = std::string(tfx_run_dir(ctx)) + "/contacts.txt";
  std::FILE* f = std::fopen(path.c_str(), "a");
  if (!f) {
    tfx_fail(ctx, "usr_contacts: cannot open contacts.txt");
    return;
  }
  for (size_t e = 0; e < count; ++e)
    std::fprintf(f, "%d %d %lld %lld %.17g %.17g %.17g\n", events[e].kind, events[e].wall,
                 static_cast<long long>(events[e].i_id), static_cast<long long>(events[e].j_id), events[e].overlap,
                 events[e].max_overlap, events[e].previous_max_overlap);
  std::fclose(f);
}
