// A minimal Chrome DevTools Protocol client over --remote-debugging-pipe (no WebSocket, no npm
// package, no browser download): launches Debian's chromium headless and drives one page.
import { spawn } from 'node:child_process';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';

export class Browser {
  // width x height: the page's viewport [CSS px].
  static async launch(executable, { width = 960, height = 640, extra = [] } = {}) {
    const profile = mkdtempSync(join(tmpdir(), 'evg-chromium-'));
    const args = [
      '--headless=new', '--remote-debugging-pipe', '--no-sandbox', '--no-first-run',
      '--no-default-browser-check', '--disable-extensions', '--mute-audio',
      // WebGL without a GPU: Chromium's software renderer.
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
      // A headless page counts as hidden now and then; hidden pages get no animation frames.
      '--disable-renderer-backgrounding', '--disable-background-timer-throttling',
      '--disable-backgrounding-occluded-windows',
      `--window-size=${width},${height}`, `--user-data-dir=${profile}`, ...extra, 'about:blank',
    ];
    const child = spawn(executable, args, { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
    const browser = new Browser(child, profile);
    await browser.attach(width, height);
    return browser;
  }

  constructor(child, profile) {
    this.child = child;
    this.profile = profile;
    this.nextId = 1;
    this.pending = new Map();
    this.stderr = '';
    this.exited = new Promise((resolve) => child.on('exit', resolve));
    child.stderr.on('data', (d) => { this.stderr = (this.stderr + d).slice(-4000); });
    let buffer = Buffer.alloc(0);
    child.stdio[4].on('data', (chunk) => {
      buffer = Buffer.concat([buffer, chunk]);
      let end;
      while ((end = buffer.indexOf(0)) >= 0) {
        const message = JSON.parse(buffer.subarray(0, end).toString('utf8'));
        buffer = buffer.subarray(end + 1);
        const waiter = this.pending.get(message.id);
        if (!waiter) continue;
        this.pending.delete(message.id);
        if (message.error) waiter.reject(new Error(`${waiter.method}: ${message.error.message}`));
        else waiter.resolve(message.result);
      }
    });
    child.on('exit', (code) => {
      for (const w of this.pending.values())
        w.reject(new Error(`chromium exited (${code}) during ${w.method}: ${this.stderr}`));
      this.pending.clear();
    });
  }

  send(method, params = {}, sessionId = this.sessionId) {
    const id = this.nextId++;
    const message = { id, method, params };
    if (sessionId) message.sessionId = sessionId;
    return new Promise((resolve, reject) => {
      this.pending.set(id, { resolve, reject, method });
      this.child.stdio[3].write(JSON.stringify(message) + '\0');
    });
  }

  async attach(width, height) {
    const { targetInfos } = await this.send('Target.getTargets', {}, null);
    let page = targetInfos.find((t) => t.type === 'page');
    if (!page) page = await this.send('Target.createTarget', { url: 'about:blank' }, null);
    const { sessionId } = await this.send('Target.attachToTarget',
                                          { targetId: page.targetId, flatten: true }, null);
    this.sessionId = sessionId;
    await this.send('Page.enable');
    await this.send('Runtime.enable');
    await this.send('Emulation.setDeviceMetricsOverride',
                    { width, height, deviceScaleFactor: 1, mobile: false });
  }

  navigate(url) { return this.send('Page.navigate', { url }); }

  // Evaluates an expression in the page (awaiting a promise) and returns its value.
  async evaluate(expression) {
    const r = await this.send('Runtime.evaluate',
                              { expression, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) {
      const e = r.exceptionDetails;
      throw new Error(`page: ${e.exception ? e.exception.description : e.text} in ${expression}`);
    }
    return r.result.value;
  }

  // Polls until the expression is truthy; returns its value.
  async waitFor(expression, timeoutMs = 60000) {
    const end = Date.now() + timeoutMs;
    for (;;) {
      const v = await this.evaluate(expression);
      if (v) return v;
      if (Date.now() > end) throw new Error(`timed out waiting for ${expression}`);
      await new Promise((r) => setTimeout(r, 100));
    }
  }

  async screenshot() {
    const { data } = await this.send('Page.captureScreenshot', { format: 'png' });
    return Buffer.from(data, 'base64');
  }

  async close() {
    try {
      await Promise.race([this.send('Browser.close', {}, null),
                          new Promise((r) => setTimeout(r, 3000))]);
    } catch { /* it is going anyway */ }
    const timer = setTimeout(() => this.child.kill('SIGKILL'), 3000);
    await this.exited;
    clearTimeout(timer);
    rmSync(this.profile, { recursive: true, force: true });
  }
}
