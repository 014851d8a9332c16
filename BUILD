# visim: a visual-inertial sensor simulator. See README.md.
exports_files(["README.md"])
