/* The vxt tool: dispatch to the subcommands (cmd_*.c; the help text is usage.c). */
#include "tool.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

int main(int argc, char **argv) {
    if (argc < 2) {
        tool_usage(stderr);
        return EXIT_USAGE;
    }
    const char *cmd = argv[1];
    int n = argc - 2;
    char **rest = argv + 2;
    if (!strcmp(cmd, "bake")) return cmd_bake(n, rest);
    if (!strcmp(cmd, "info")) return cmd_info(n, rest);
    if (!strcmp(cmd, "verify")) return cmd_verify(n, rest);
    if (!strcmp(cmd, "trace")) return cmd_trace(n, rest);
    if (!strcmp(cmd, "render")) return cmd_render(n, rest);
    if (!strcmp(cmd, "eval")) return cmd_eval(n, rest);
    if (!strcmp(cmd, "export")) return cmd_export(n, rest);
    if (!strcmp(cmd, "merge")) return cmd_merge(n, rest);
    if (!strcmp(cmd, "help") || !strcmp(cmd, "--help") || !strcmp(cmd, "-h")) {
        if (argc > 2)
            tool_usage_of(argv[2], stdout);
        else
            tool_usage(stdout);
        return 0;
    }
    if (!strcmp(cmd, "--version")) {
        int fma, fmi;
        const char *lib = vxt_version(NULL, NULL, NULL, &fma, &fmi);
        printf("vxt %s (container %d.%d)\n", lib, fma, fmi);
        return 0;
    }
    fprintf(stderr, "%s: unknown command '%s'\n", prog, cmd);
    tool_usage(stderr);
    return EXIT_USAGE;
}
