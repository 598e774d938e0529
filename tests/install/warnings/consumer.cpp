// Includes backsub's public and generated headers, and has a warning of its own (an unused
// variable), which must stay a warning.
#include <backsub/backsub.h>

int consumerWarns() {
  int unused = 0;
  return 1;
}
