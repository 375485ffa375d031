/**
 * The side panel: connection status, playback buttons, the simulation's parameters (numeric
 * environment values and each tensegrity object's k_pp, k_aa, k_ap, applied with `tsg/set`,
 * the server's refusal shown), each object's bending stiffness EI, and the users present.
 * @module panel
 */

const OBJECT_KEYS = ['k_pp', 'k_aa', 'k_ap'];
const REFRESH_MS = 1000;

/**
 * @param {string} tag
 * @param {Record<string, any>} [props]
 * @param {(Node|string)[]} [children]
 */
function el(tag, props = {}, children = []) {
  const e = Object.assign(document.createElement(tag), props);
  for (const c of children) e.append(c);
  return e;
}

/** @param {number[]} rgba 0..1 @returns {string} a CSS colour */
export function cssColor(rgba) {
  const [r, g, b] = (rgba ?? [1, 1, 1]).map((x) => Math.round(Math.min(Math.max(x, 0), 1) * 255));
  return `rgb(${r}, ${g}, ${b})`;
}

/** @param {number} ps simulated time in picoseconds @returns {string} e.g. "1.565 ms" */
export function formatTime(ps) {
  const units = [['s', 1e12], ['ms', 1e9], ['µs', 1e6], ['ns', 1e3], ['ps', 1]];
  const [unit, size] = units.find(([, size]) => Math.abs(ps) >= size) ?? units[units.length - 1];
  return `${(ps / size).toPrecision(4)} ${unit}`;
}

export class Panel {
  /**
   * @param {HTMLElement} root
   * @param {import('./protocol.js').NanoverClient} client
   * @param {() => string} playerId
   */
  constructor(root, client, playerId) {
    this.client = client;
    this.playerId = playerId;
    this.status = el('div', { className: 'status', id: 'status', textContent: 'not connected' });
    this.clock = el('div', { className: 'clock', id: 'clock' });
    const button = (id, label, command) =>
      el('button', { id, textContent: label, onclick: () => this.run(command) });
    this.buttons = el('div', { className: 'buttons' }, [
      button('play', 'Play', 'playback/play'),
      button('pause', 'Pause', 'playback/pause'),
      button('step', 'Step', 'playback/step'),
      button('reset', 'Reset', 'playback/reset'),
    ]);
    this.error = el('div', { className: 'error', id: 'error' });
    this.params = el('div', { className: 'params', id: 'params' });
    this.users = el('ul', { className: 'users', id: 'users' });
    root.append(
      this.status, this.clock, this.buttons, this.error,
      el('h3', { textContent: 'Parameters' }), this.params,
      el('h3', { textContent: 'Users' }), this.users,
    );
    /** @type {string} the layout the inputs were built for */
    this.layout = '';
    /** @type {Map<string, HTMLInputElement>} */
    this.inputs = new Map();
    /** @type {Map<string, HTMLElement>} */
    this.stiffness = new Map();
    this.paused = null;
    this.everOpen = false;

    client.addEventListener('status', (e) => this.onStatus(e.detail.status));
    client.addEventListener('state', () => this.showUsers());
    client.addEventListener('frame', (e) => this.showClock(e.detail.frame));
    setInterval(() => this.refresh(), REFRESH_MS);
  }

  /** @param {string} status the client's, from its status event */
  onStatus(status) {
    if (status === 'open') this.everOpen = true;
    this.showStatus();
    this.showUsers();
    if (status === 'open') this.refresh();
  }

  /** The status line: connection, and running or paused. */
  showStatus() {
    const status = this.client.status;
    const closed = this.everOpen ? 'disconnected, retrying' : 'cannot connect (a server with a token needs ?token=… in the address)';
    const text = { connecting: 'connecting…', open: 'connected', closed }[status] ?? status;
    const playing = this.paused === null || status !== 'open' ? '' : this.paused ? ' · paused' : ' · running';
    this.status.textContent = text + playing;
    this.status.dataset.status = status;
    if (this.paused !== null) this.status.dataset.paused = String(this.paused);
  }

  /** @param {Record<string, any>} frame */
  showClock(frame) {
    const cycle = frame['system.simulation.counter'];
    const ps = frame['system.simulation.time'];
    if (cycle === undefined) return;
    this.clock.textContent = `cycle ${cycle}` + (typeof ps === 'number' ? ` · ${formatTime(ps)}` : '');
  }

  /** @param {string} name a playback command */
  async run(name) {
    try {
      await this.client.command(name);
      this.error.textContent = '';
    } catch (e) {
      this.error.textContent = `${name}: ${e.message}`;
    }
    this.refresh();
  }

  /** Asks for the parameters again (EI and paused change without us). */
  async refresh() {
    if (this.client.status !== 'open') return;
    try {
      this.showParameters(await this.client.command('tsg/parameters'));
    } catch {
      /* disconnected meanwhile: the status line says so */
    }
  }

  /** @param {{environment: Record<string, any>, objects: any[], paused: boolean}} p */
  showParameters(p) {
    this.paused = Boolean(p.paused);
    this.showStatus();
    const env = Object.entries(p.environment ?? {}).filter(([, v]) => typeof v === 'number');
    // tsg/set names an object, and sets every object of that name: one box per name.
    /** @type {Map<string, any[]>} */
    const byName = new Map();
    for (const o of p.objects ?? [])
      if (o.parameters && OBJECT_KEYS.some((k) => k in o.parameters)) byName.set(o.name, [...(byName.get(o.name) ?? []), o]);
    const groups = [...byName.values()];
    const layout = JSON.stringify([env.map(([k]) => k), groups.map((g) => [g[0].name, g.length])]);
    if (layout !== this.layout) this.build(env, groups, layout);
    for (const [k, v] of env) this.setValue(`environment/${k}`, v);
    for (const [first] of groups) {
      for (const k of OBJECT_KEYS) this.setValue(`object/${first.name}/${k}`, first.parameters[k]);
      const ei = first.parameters.ei_n_m2;
      const text = this.stiffness.get(first.name);
      if (text) text.textContent = `EI ${typeof ei === 'number' ? ei.toExponential(3) : '?'} N m²` + (first.parameters.stable === false ? ' (unstable)' : '');
    }
  }

  /** @param {string} id @param {number} value */
  setValue(id, value) {
    const input = this.inputs.get(id);
    if (input && document.activeElement !== input && typeof value === 'number') input.value = String(value);
  }

  /**
   * @param {[string, number][]} env
   * @param {any[][]} groups objects by name
   * @param {string} layout
   */
  build(env, groups, layout) {
    this.layout = layout;
    this.inputs.clear();
    this.stiffness.clear();
    this.params.replaceChildren();
    const row = (id, label, args) => {
      const input = el('input', { type: 'number', step: 'any', id: `param-${id.replaceAll('/', '-')}` });
      input.addEventListener('change', () => this.apply(args, input));
      this.inputs.set(id, input);
      return el('label', { className: 'row' }, [el('span', { textContent: label }), input]);
    };
    const envBox = el('fieldset', {}, [el('legend', { textContent: 'environment' })]);
    for (const [k] of env) envBox.append(row(`environment/${k}`, k, { table: 'environment', key: k }));
    this.params.append(envBox);
    for (const group of groups) {
      const o = group[0];
      const legend = `${o.name} (${o.type})` + (group.length > 1 ? ` ×${group.length}` : '');
      const box = el('fieldset', {}, [el('legend', { textContent: legend })]);
      for (const k of OBJECT_KEYS)
        if (k in o.parameters) box.append(row(`object/${o.name}/${k}`, k, { table: 'object', object: o.name, key: k }));
      const ei = el('div', { className: 'ei' });
      this.stiffness.set(o.name, ei);
      box.append(ei);
      this.params.append(box);
    }
  }

  /** @param {Record<string, any>} args tsg/set's table, key (and object) @param {HTMLInputElement} input */
  async apply(args, input) {
    const value = Number(input.value);
    try {
      const p = await this.client.command('tsg/set', { ...args, value });
      this.error.textContent = '';
      input.blur();
      this.showParameters(p);
    } catch (e) {
      this.error.textContent = `${args.key}: ${e.message}`;
      input.blur();
      this.refresh();
    }
  }

  /** The users present: everyone with an avatar (ourselves marked). */
  showUsers() {
    const items = [];
    for (const [key, a] of this.client.state) {
      if (!key.startsWith('avatar.')) continue;
      const id = key.slice('avatar.'.length);
      const swatch = el('span', { className: 'swatch' });
      swatch.style.background = cssColor(a?.color);
      const item = el('li', {}, [swatch, `${a?.name ?? id}${id === this.playerId() ? ' (you)' : ''}`]);
      item.dataset.player = id;
      items.push(item);
    }
    this.users.replaceChildren(...items);
  }
}
