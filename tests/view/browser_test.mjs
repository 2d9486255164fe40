// The pages of `tangent view` in a real browser (tools/view/README.md#tests): Debian's chromium,
// headless, driven by puppeteer-core. Every page loads without a console error, shows what its
// data holds (read back from window.tangentView), reacts to the mouse and the slider as a person
// would use it, and looks like its reference screenshot within a tolerance.
//
//   node tests/view/browser_test.mjs --npm DIR --chromium /usr/bin/chromium --pages DIR \
//        --references tests/view/references --out DIR [--update] [--expect-objects a,b,c]
//
// --update writes the screenshots as the new references (after a change that should change them:
// look at them first). A failing comparison writes NAME.diff.png beside NAME.png in --out.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const args = {};
for (let i = 2; i < process.argv.length; ++i) {
  const a = process.argv[i];
  if (!a.startsWith('--')) throw new Error(`unexpected argument ${a}`);
  const key = a.slice(2);
  args[key] = i + 1 < process.argv.length && !process.argv[i + 1].startsWith('--') ? process.argv[++i] : true;
}
for (const k of ['npm', 'chromium', 'pages', 'references', 'out'])
  if (!args[k]) throw new Error(`--${k} is required (see the comment at the top of ${process.argv[1]})`);
if (!fs.existsSync(args.chromium)) throw new Error(`no browser at ${args.chromium} (Debian: apt-get install chromium)`);
const require = createRequire(path.resolve(args.npm, 'package.json'));
const puppeteer = require('puppeteer-core');
const { PNG } = require('pngjs');
fs.mkdirSync(args.out, { recursive: true });

let failures = 0;
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) ++failures;
};

// Screenshots differ between machines by antialiasing and font hinting, not by content: a pixel
// counts as different when its channels differ by more than 64 in sum, and a page fails when
// more than 2 % of its pixels do.
function compare(name, shot) {
  const reference = path.join(args.references, `${name}.png`);
  if (args.update) {
    fs.copyFileSync(shot, reference);
    console.log(`updated ${reference}`);
    return;
  }
  if (!fs.existsSync(reference)) return check(false, `${name}: no reference screenshot ${reference} (run with --update)`);
  const a = PNG.sync.read(fs.readFileSync(reference)), b = PNG.sync.read(fs.readFileSync(shot));
  if (a.width !== b.width || a.height !== b.height)
    return check(false, `${name}: screenshot ${b.width}x${b.height}, reference ${a.width}x${a.height}`);
  const diff = new PNG({ width: a.width, height: a.height });
  let differing = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.abs(a.data[i] - b.data[i]) + Math.abs(a.data[i + 1] - b.data[i + 1]) + Math.abs(a.data[i + 2] - b.data[i + 2]);
    const on = d > 64;
    differing += on;
    diff.data[i] = on ? 255 : a.data[i] / 3;
    diff.data[i + 1] = on ? 0 : a.data[i + 1] / 3;
    diff.data[i + 2] = on ? 0 : a.data[i + 2] / 3;
    diff.data[i + 3] = 255;
  }
  const share = differing / (a.width * a.height);
  if (share > 0.02) fs.writeFileSync(path.join(args.out, `${name}.diff.png`), PNG.sync.write(diff));
  check(share <= 0.02, `${name}: ${(100 * share).toFixed(2)} % of pixels differ from ${reference} (at most 2 %)`);
}

const browser = await puppeteer.launch({
  executablePath: args.chromium,
  headless: true,
  // software WebGL (SwiftShader): the same pixels without a GPU, in a container or CI
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--hide-scrollbars', '--font-render-hinting=none'],
});

async function open(name) {
  const file = path.join(args.pages, `${name}.html`);
  const page = await browser.newPage();
  await page.setViewport({ width: 1200, height: 800, deviceScaleFactor: 1 });
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(e.message));
  // nothing may be fetched: every request but the page itself (and its data: URLs) fails the test
  const requests = [];
  await page.setRequestInterception(true);
  page.on('request', (r) => {
    const url = r.url();
    if (url.startsWith('data:') || url === pathToFileURL(file).href) return r.continue();
    requests.push(url);
    r.abort();
  });
  await page.goto(pathToFileURL(file).href);
  const ready = await page.waitForFunction('window.tangentView && window.tangentView.ready', { timeout: 30000 }).then(() => true, () => false);
  check(ready, `${name}: the page is ready`);
  check(errors.length === 0, `${name}: no console errors${errors.length ? ': ' + errors.join(' | ') : ''}`);
  check(requests.length === 0, `${name}: no network requests${requests.length ? ': ' + requests.join(' ') : ''}`);
  const size = fs.statSync(file).size;
  check(size < 10 * 1024 * 1024, `${name}: ${(size / 1048576).toFixed(1)} MB (under 10 MB)`);
  return page;
}
const state = (page, expr, ...rest) => page.evaluate(expr, ...rest);
async function shoot(page, name) {
  const shot = path.join(args.out, `${name}.png`);
  await page.screenshot({ path: shot });
  compare(name, shot);
}

// ---- scene
{
  const page = await open('scene');
  const objects = await state(page, () => tangentView.objects);
  if (args['expect-objects']) {
    const expected = args['expect-objects'].split(',');
    check(JSON.stringify([...objects].sort()) === JSON.stringify([...expected].sort()), `scene: objects ${objects.join(',')}`);
  }
  const boxes = await state(page, () => tangentView.boxes);
  check(boxes.length > 0 && boxes.every((b) => objects.includes(b.name)), `scene: ${boxes.length} boxes, each an object's`);
  check((await state(page, () => tangentView.cameras.length)) > 0, 'scene: cameras drawn');
  await shoot(page, 'scene');
  // click the middle of a box on the canvas: its summary row shows
  const target = boxes[0].name;
  const [x, y] = await state(page, (n) => tangentView.screenOf(tangentView.boxCenter(n)), target);
  await page.mouse.click(x, y);
  const picked = await state(page, () => tangentView.selected);
  check(objects.includes(picked), `scene: a click on ${target}'s box selects an object (${picked})`);
  const info = await page.$eval('#info', (e) => e.textContent);
  check(info.includes(picked) && info.includes('points') && info.includes('views'), 'scene: the panel shows its summary row');
  // and a click on a name in the list
  await page.click(`#legend .item[data-name="${objects[objects.length - 1]}"]`);
  check((await state(page, () => tangentView.selected)) === objects[objects.length - 1], 'scene: a click on a name selects it');
  await page.close();
}

// ---- robot
{
  const page = await open('robot');
  const links = await state(page, () => tangentView.links);
  check(links.length > 3, `robot: ${links.length} links`);
  await shoot(page, 'robot');
  // hover each link's first sphere until one answers: the panel shows that link's coverage
  let hovered = null;
  for (const link of [...links].reverse()) {
    const [x, y] = await state(page, (n) => tangentView.screenOf(tangentView.linkPoint(n)), link);
    await page.mouse.move(x, y);
    hovered = await state(page, () => tangentView.hovered || null);
    if (hovered) break;
  }
  const info = await page.$eval('#info', (e) => e.textContent);
  check(hovered && info.includes(hovered) && info.includes('coverage') && info.includes('excess'), `robot: hovering shows ${hovered}'s coverage`);
  await page.close();
}

// ---- replay
{
  const page = await open('replay');
  const frames = await state(page, () => tangentView.frames);
  check(frames > 10, `replay: ${frames} steps`);
  const link = await state(page, () => tangentView.links[tangentView.links.length - 3]);
  const before = await state(page, (n) => tangentView.linkPose(n), link);
  // drag the slider's thumb to about 60 %
  const slider = await page.$('#slider');
  const box = await slider.boundingBox();
  await page.mouse.click(box.x + 0.6 * box.width, box.y + box.height / 2);
  const frame = await state(page, () => tangentView.frame);
  const after = await state(page, (n) => tangentView.linkPose(n), link);
  const moved = before.some((v, i) => Math.abs(v - after[i]) > 1e-4);
  check(frame > 0.4 * frames && frame < 0.8 * frames, `replay: the slider set step ${frame} of ${frames}`);
  check(moved, `replay: the slider moved ${link}`);
  const time = await page.$eval('#time', (e) => e.textContent);
  check(/t = [0-9.]+ s/.test(time), `replay: the time and status show (${time})`);
  await page.evaluate(() => tangentView.setFrame(tangentView.frames - 1));
  const touching = await state(page, () => tangentView.touching);
  check(touching.length > 0, `replay: rows touch at the last step (${touching.slice(0, 3).join('; ')})`);
  const info = await page.$eval('#info', (e) => e.textContent);
  check(touching.every((t) => info.includes(t)), 'replay: the panel lists them');
  await page.evaluate((f) => tangentView.setFrame(f), frame);
  await shoot(page, 'replay');
  // play runs the clock forward
  await page.evaluate(() => tangentView.setFrame(0));
  await page.click('#play');
  await new Promise((r) => setTimeout(r, 700));
  const playing = await state(page, () => tangentView.frame);
  check(playing > 0, `replay: play advanced to step ${playing}`);
  await page.close();
}

await browser.close();
console.log(failures ? `${failures} checks failed` : 'all checks passed');
process.exit(failures ? 1 : 0);
