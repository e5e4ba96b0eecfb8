// WebXR emulation for the vrz runtime (?xr=emulate): IWER, Meta's WebXR emulation runtime, installs an
// emulated Quest 3 as navigator.xr, with the headset at 1.6 m above the floor. For testing and for
// desktops without a headset; a real WebXR browser never loads this file.
import { XRDevice, metaQuest3 } from 'iwer';

export function installEmulatedXR() {
  const device = new XRDevice(metaQuest3);
  device.installRuntime({ forceInstall: true });
  return device;
}
