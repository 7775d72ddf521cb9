/* The vxt tool's help text: the whole usage and one verb's part of it (vxt
 * help VERB, vxt VERB --help), below the verbs and the option parser that
 * print it. */
#include "tool.h"

#include <stdio.h>
#include <string.h>

static const char usage_text[] =
    "vxt %s: volumetric textures (optical depth on the faces of a box)\n\n"
    "usage:\n"
    "  vxt bake SCENE|VOLUME -o OUT.vxt [--cells N] [--angles N] [--param hemioct|paper|pairs]\n"
    "           [--layout nodes|centres] [--interp bilinear|cubic] [--threads N] [--half] [--tile N]\n"
    "           [--box x0 y0 z0 x1 y1 z1]\n"
    "           [--max-error E | --max-tau-error E]  (tables coded within E at every sample; without\n"
    "            --cells/--angles the baker picks the resolution: p99 error <= E on held-out lines)\n"
    "           [--error-metric scales|transmittance|tau]  (what --max-error bounds at a sample:\n"
    "            default scales, |d exp(-k tau)| for every k in [1/4, 4], which keeps tau where T is\n"
    "            small; transmittance caps tau near -ln(E/2))\n"
    "           [--auto-rays N] [--auto-check-rays N]  (held-out lines for that choice's\n"
    "           search, default 3000, and its check, default 30000)\n"
    "           [--lines-once]  (per-face tables: each line at one end only, 60-70 percent of the bytes)\n"
    "           [--levels N]  (levels of detail, 0 = default pyramid, 1 = finest only)\n"
    "           [--profiles [--profile-error E]]  (face pairs: each line's cumulative tau, for\n"
    "            segments and rays from inside; knots within E in tau)\n"
    "           [--sketch N]  (a density sketch of N cells on the longest edge, for the same)\n"
    "           [--light DX DY DZ [--light-cells N]]  (a light volume: shadow rays toward that\n"
    "            light in one lookup)\n"
    "           [--radiance [--light-color R G B] [--albedo A | --albedo R G B] [--phase-g G]\n"
    "            [--radiance-steps N] [--emission GRID [--emission-scale S] [--emission-color R G B]]]\n"
    "            (with --light: the light scattered once along every line; --emission: light emitted\n"
    "            per unit length, S x GRID's density in colour R G B (default white), a file or a\n"
    "            grid of the .vdb input)\n"
    "           [--quiet] [volume flags]\n"
    "           [--part I/N]  (part I of N, 0-based, written as a part file: bake each, then vxt merge)\n"
    "  vxt info FILE [--json] [--chunks] [--resident f16|q8]  (--resident: read whole and held so,\n"
    "           the largest change holding makes to a value)\n"
    "  vxt verify FILE...\n"
    "  vxt trace FILE [--hit] [--lazy] [--half | --resident f32|f16|q8] [--footprint WIDTH SPREAD]\n"
    "           [--segments] [--rays RAYS]\n"
    "           rays (ox oy oz dx dy dz a line) from RAYS or stdin; --lazy reads only the chunks needed;\n"
    "           --half holds face-pair tables as binary16 (--resident f16), q8 in a byte a value;\n"
    "           --segments: ax ay az bx by bz a line\n"
    "  vxt trace - --rays RAYS [--partial] [--hit]   the texture streamed from stdin (a pipe)\n"
    "  vxt render FILE -o IMG.exr|IMG.png [--size W H] [--eye x y z] [--at x y z]\n"
    "           [--up x y z] [--fov DEG] [--footprint | --level L]\n"
    "           [--depth-plane nx ny nz d | --depth Z.exr]  (rays stop at a plane or a depth image)\n"
    "           [--reference SCENE|VOLUME [--reference-spp N]] [--half | --resident f32|f16|q8]\n"
    "           [--lit] [--threads N]\n"
    "           [volume flags]  (--lit: radiance and alpha of a file with radiance tables;\n"
    "            --threads: default every core, the same image for any count)\n"
    "  vxt eval FILE --reference SCENE|VOLUME [--rays N] [--seed S] [--level L]\n"
    "           [--half | --resident f32|f16|q8] [--lit]\n"
    "           [--json] [volume flags]\n"
    "  vxt export FILE -o TABLES.exr [--level L|all] [--float] [--json SIDECAR]\n"
    "           the decoded tables as GPU texture layers (half float unless --float), the geometry in\n"
    "           vxt* EXR attributes and a JSON sidecar (default TABLES.json)\n"
    "  vxt merge PART.vxtp... -o OUT.vxt [--quiet]\n"
    "           the parts of one bake into the file the whole bake writes, bit for bit\n"
    "  vxt help | --version\n\n"
    "SCENE is text, one item a line ('#' comments):\n"
    "  box xmin ymin zmin xmax ymax zmax\n"
    "  gaussian cx cy cz sigma density\n"
    "  sphere cx cy cz radius density\n"
    "  noise cx cy cz rx ry rz density octaves seed   (procedural cloud)\n"
    "VOLUME is a NRRD (.nhdr, .nrrd), a raw file (.raw, with --dims and --type) or an\n"
    "OpenVDB float grid (.vdb, --grid NAME; when built with OpenVDB).\n"
    "volume flags: --scale S  --filter trilinear|nearest  --dims X Y Z  --type u8|u16|i16|f32\n"
    "  --endian little|big  --spacing x y z  --origin x y z  --transfer v:e,v:e,...  --grid NAME\n"
    "  --emission GRID  (render/eval --lit --reference: the emission of a file baked with one;\n"
    "   an OpenVDB reference finds the grid the file names by itself)\n";

void tool_usage(FILE *f) {
    fprintf(f, usage_text, VXT_VERSION_STRING);
}

void tool_usage_of(const char *verb, FILE *f) {
    /* the command's lines of the usage: from "  vxt VERB" to the next command */
    char head[32];
    snprintf(head, sizeof head, "  vxt %s ", verb);
    const char *p = strstr(usage_text, head);
    if (!p) {
        tool_usage(f);
        return;
    }
    const char *end = strstr(p + 1, "\n  vxt ");
    while (end && !strncmp(end + 1, head, strlen(head))) /* more forms of the same command */
        end = strstr(end + 1, "\n  vxt ");
    const char *tail = strstr(usage_text, "SCENE is text");
    fprintf(f, "usage:\n%.*s\n\n", (int)(end ? end - p : (long)strlen(p)), p);
    if (tail && (strstr(head, "bake") || strstr(head, "render") || strstr(head, "eval"))) fputs(tail, f);
}
