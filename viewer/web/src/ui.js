// The side panel: colour switch with the verdict key, height slider and band buttons,
// navigation buttons, the run's scores, and the images of a clicked stop.
const $ = (id) => document.getElementById(id);

// Verdicts the truth mode draws (the cells called occupied or truly occupied), in the order of
// `evgrid score --pictures`' key.
const DRAWN_VERDICTS = ['false free', 'missed', 'false occupied', 'true occupied', 'unobserved'];

export function drawKey(scene, perVerdict) {
  const key = $('key');
  key.innerHTML = '';
  for (const v of scene.verdicts) {
    if (!DRAWN_VERDICTS.includes(v.name)) continue;
    const li = document.createElement('li');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = `rgb(${v.rgb.join(',')})`;
    li.append(swatch, `${v.name} (${perVerdict[v.code].toLocaleString('en')})`);
    key.append(li);
  }
}

export function setupBands(scene, onBand) {
  const box = $('bands');
  for (const b of scene.bands) {
    const button = document.createElement('button');
    button.dataset.band = b.name;
    button.textContent = b.name;
    button.title = `${b.min_m} to ${b.max_m} m above the floor`;
    box.append(button);
  }
  box.addEventListener('click', (e) => {
    const name = e.target.dataset && e.target.dataset.band;
    if (name) onBand(name);
  });
}

export function markBand(name) {
  for (const b of $('bands').querySelectorAll('button'))
    b.classList.toggle('on', b.dataset.band === name);
}

export function showScores(scores) {
  const all = scores && scores.bands && scores.bands.all;
  if (!all) return;
  const rows = [['occupied F1', all.occupied_f1], ['occupied F1 (1 cell)', all.occupied_f1_tol1],
                ['false free rate', all.false_free_rate], ['unknown fraction', all.unknown_fraction],
                ['accuracy median [m]', all.accuracy_m && all.accuracy_m.median]];
  const table = $('score-table');
  for (const [name, value] of rows) {
    const tr = table.insertRow();
    tr.insertCell().textContent = name;
    tr.insertCell().textContent = value === null || value === undefined ? '-' : value.toFixed(3);
  }
  $('scores').hidden = false;
}

// Shows the plain images of each view of the stop; returns the <img> elements.
export function showStop(stop) {
  $('stop-title').textContent = `stop ${stop.stop}: ${stop.views.length} views`;
  const box = $('stop-images');
  box.innerHTML = '';
  const images = [];
  for (const v of stop.views) {
    const fig = document.createElement('figure');
    const row = document.createElement('div');
    row.className = 'row';
    for (const src of v.images) {
      const img = document.createElement('img');
      img.src = src;
      img.alt = `${v.id} ${src.split('/').pop()}`;
      row.append(img);
      images.push(img);
    }
    const caption = document.createElement('figcaption');
    const deg = Math.round((v.heading_rad * 180) / Math.PI);
    caption.textContent = `${v.id}, heading ${deg} deg`;
    fig.append(row, caption);
    box.append(fig);
  }
  $('stop-panel').hidden = false;
  return images;
}

export function hideStop() {
  $('stop-panel').hidden = true;
}

export { $ };
