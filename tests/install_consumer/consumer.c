/* Links the installed flexride plugin into an ODE program and checks its configuration. */
#include <ode/ode.h>
#include <stdio.h>
#include <string.h>

#include "flexride/flexride.h"

int main(void) {
  dInitODE2(0);
  frError err;
  fr_error_clear(&err);
  int rc =
      fr_check_ode(&err) == FR_OK && strcmp(fr_version(), FLEXRIDE_VERSION_STRING) == 0 ? 0 : 1;
  printf("consumer: flexride %s, ODE double: %s\n", fr_version(), rc ? "no" : "yes");
  dCloseODE();
  return rc;
}
