// Builds the page into OUT (default ../../build/web): type-checks with tsc,
// bundles src/app.ts and src/app.css with esbuild into assets whose names
// carry their content hash, and writes index.html naming them. With --tests,
// also bundles test/unit/*.test.ts into out/test/ for node's test runner.
// Usage: node build.mjs [--out DIR] [--tests]
import { build } from "esbuild";
import { execFileSync } from "node:child_process";
import { createHash } from "node:crypto";
import { mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const args = process.argv.slice(2);
const outArg = args.indexOf("--out");
const out = outArg >= 0 ? args[outArg + 1] : join(here, "../../build/web");

execFileSync(join(here, "node_modules/.bin/tsc"), ["-p", join(here, "tsconfig.json")], { stdio: "inherit" });

const result = await build({
  entryPoints: [join(here, "src/app.ts"), join(here, "src/app.css")],
  bundle: true,
  minify: true,
  format: "esm",
  target: "es2022",
  write: false,
  outdir: "assets",
  logLevel: "warning",
});

rmSync(out, { recursive: true, force: true });
mkdirSync(join(out, "assets"), { recursive: true });
const names = {};
for (const f of result.outputFiles) {
  const base = f.path.split("/").pop(); // app.js, app.css
  const hash = createHash("sha256").update(f.contents).digest("hex").slice(0, 12);
  const [stem, ext] = base.split(".");
  names[base] = `${stem}.${hash}.${ext}`;
  writeFileSync(join(out, "assets", names[base]), f.contents);
}
const html = readFileSync(join(here, "src/index.html"), "utf8").replace(/\{\{(app\.(?:js|css))\}\}/g, (_m, n) => names[n]);
writeFileSync(join(out, "index.html"), html);
console.log(`web: ${Object.values(names).join(", ")} -> ${out}`);

if (args.includes("--tests")) {
  const dir = join(here, "test/unit");
  const tests = readdirSync(dir).filter((n) => n.endsWith(".test.ts")).map((n) => join(dir, n));
  await build({ entryPoints: tests, bundle: true, format: "esm", platform: "node", target: "node20", outdir: join(here, "out/test"), outExtension: { ".js": ".mjs" }, logLevel: "warning" });
}
