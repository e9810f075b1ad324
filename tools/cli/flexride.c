/* flexride: the command line. Dispatches to the commands of the table below; as the host
 * program it initialises ODE once for the commands (the library leaves that to its host). */
#include <ode/ode.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* The command table, in the order --help lists them; NULL-terminated. */
static const frCommand *const fr_commands[] = {
    &fr_cmd_metrics, &fr_cmd_modes,       &fr_cmd_frf,    &fr_cmd_beam, &fr_cmd_run,
    &fr_cmd_compare, &fr_cmd_kc,          &fr_cmd_linear, &fr_cmd_rig,  &fr_cmd_road,
    &fr_cmd_sweep,   &fr_cmd_sweep_merge, NULL,
};

static void fr_print_help(void) {
  printf("usage: flexride [--version] [--help] [--quiet] <command> [options]\n\n"
         "Vehicle ride comfort with a flexible body, on ODE.\n\ncommands:\n");
  for (size_t i = 0; fr_commands[i]; i++)
    printf("  %-10s %s\n", fr_commands[i]->name, fr_commands[i]->summary);
  printf("\n'flexride <command> --help' describes a command.\n"
         "--out DIR defaults to out/<the input file's name without its extension>.\n"
         "exit codes: 0 ok; 1 a run that failed (what it wrote is kept); 2 bad input or usage\n"
         "(refused before any work, nothing written); 128 + the signal when stopped by SIGTERM\n"
         "(143), SIGINT (130) or SIGHUP (129), its staging folder removed.\n");
}

int main(int argc, char **argv) {
  frCli cli = {0, argv[0]};
  int i = 1;
  for (; i < argc && argv[i][0] == '-'; i++) {
    if (!strcmp(argv[i], "--version")) {
      char libs[512];
      fr_library_versions(libs, sizeof libs);
      printf("flexride %s\n%s\n", fr_version(), libs);
      return 0;
    } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      fr_print_help();
      return 0;
    } else if (!strcmp(argv[i], "--quiet") || !strcmp(argv[i], "-q")) {
      cli.quiet = 1;
    } else {
      fprintf(stderr, "flexride: unknown option '%s'\nTry 'flexride --help'.\n", argv[i]);
      return 2;
    }
  }
  if (i >= argc) {
    fr_print_help();
    return 2;
  }
  /* --quiet may also follow the command name. */
  for (int j = i + 1; j < argc; j++)
    if (!strcmp(argv[j], "--quiet") || !strcmp(argv[j], "-q")) cli.quiet = 1;
  fr_cli_install_log(&cli);
  fr_cli_signals_install();
  for (size_t c = 0; fr_commands[c]; c++) {
    if (strcmp(argv[i], fr_commands[c]->name)) continue;
    if (fr_cli_wants_help(argc - i, argv + i, fr_commands[c])) return 0;
    /* ODE once per process, and its data for this (the only) thread that steps a world */
    if (!dInitODE2(0) || !dAllocateODEDataForThread(dAllocateFlagBasicData)) {
      fprintf(stderr, "flexride: the ODE library could not be initialised\n");
      return 1;
    }
    int rc = fr_commands[c]->main(argc - i, argv + i, &cli);
    dCloseODE();
    return rc;
  }
  fprintf(stderr, "flexride: unknown command '%s'\nTry 'flexride --help'.\n", argv[i]);
  return 2;
}
