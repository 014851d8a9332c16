"""The C++ sources and build flags of a set of cc_library targets, for building them outside Bazel.

libFuzzer needs clang, and Bazel's toolchain here is gcc; the fuzz smoke test therefore compiles a
fuzz target's sources itself. `cc_sources(name, deps)` writes `<name>.txt`, one entry per line:

    src <path>        a .cc file of this repository (path relative to the repository root)
    copt <flag>       a copt of a target of this repository
    define <D>        a `defines` entry (any repository)
    include <dir>     an `includes` entry of a system library, as an absolute folder
    linkopt <flag>    a linkopt (any repository)

and makes every listed source and header a runfile, so the list follows the BUILD files instead of
being kept by hand. The system libraries are `new_local_repository` rules with path /usr (see
WORKSPACE), so their `includes` are below /usr.
"""

CcSourcesInfo = provider(fields = ["srcs", "hdrs", "copts", "defines", "includes", "linkopts"])

def _attr_list(rule, name):
    return getattr(rule.attr, name, []) or []

def _cc_sources_aspect_impl(target, ctx):
    rule = ctx.rule
    local = target.label.workspace_name == ""
    srcs = [f for f in getattr(rule.files, "srcs", []) if local and f.extension in ["cc", "cpp"]]
    hdrs = [f for f in getattr(rule.files, "srcs", []) + getattr(rule.files, "hdrs", []) if local]
    copts = _attr_list(rule, "copts") if local else []
    # /usr/include is searched anyway; naming it as -isystem would break #include_next.
    includes = [] if local else ["/usr/" + d for d in _attr_list(rule, "includes") if d != "include"]
    deps = [d[CcSourcesInfo] for d in _attr_list(rule, "deps") if CcSourcesInfo in d]
    return [CcSourcesInfo(
        srcs = depset(srcs, transitive = [d.srcs for d in deps]),
        hdrs = depset(hdrs, transitive = [d.hdrs for d in deps]),
        copts = depset(copts, transitive = [d.copts for d in deps]),
        defines = depset(_attr_list(rule, "defines"), transitive = [d.defines for d in deps]),
        includes = depset(includes, transitive = [d.includes for d in deps]),
        linkopts = depset(_attr_list(rule, "linkopts"), transitive = [d.linkopts for d in deps]),
    )]

_cc_sources_aspect = aspect(
    implementation = _cc_sources_aspect_impl,
    attr_aspects = ["deps"],
)

def _cc_sources_impl(ctx):
    infos = [d[CcSourcesInfo] for d in ctx.attr.deps]
    lines = []
    for field, tag in [("srcs", "src"), ("copts", "copt"), ("defines", "define"), ("includes", "include"), ("linkopts", "linkopt")]:
        for v in depset(transitive = [getattr(i, field) for i in infos]).to_list():
            lines.append("%s %s" % (tag, v.short_path if field == "srcs" else v))
    out = ctx.actions.declare_file(ctx.label.name + ".txt")
    ctx.actions.write(out, "\n".join(lines) + "\n")
    files = depset([out], transitive = [i.srcs for i in infos] + [i.hdrs for i in infos])
    return [DefaultInfo(files = depset([out]), runfiles = ctx.runfiles(transitive_files = files))]

cc_sources = rule(
    implementation = _cc_sources_impl,
    attrs = {"deps": attr.label_list(aspects = [_cc_sources_aspect])},
)
