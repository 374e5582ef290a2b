# utm generate demand airspaces/cities/city_voronoi.yaml --uavs 50 --seed 1 --poisson 1 --r-s 2 --r-a 5 --v-max 10 --l 5
name: city_50
description: 50 missions between the 86 vertiports of city_voronoi, Poisson departures at 1/s, seed 1 (utm generate demand)
airspace: ../../airspaces/cities/city_voronoi.yaml
seed: 1
time_limit: 1648
control: {r_s: 2.0, r_a: 5.0}
vehicle: {l: 5.0, v_max: 10.0}
uavs:
- name: uav1
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-241}
  departure: 1.073
- name: uav2
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-566}
  departure: 1.381
- name: uav3
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-392-m165}
  departure: 6.757
- name: uav4
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-519-m363}
  departure: 7.123
- name: uav5
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-629}
  departure: 7.239
- name: uav6
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-392-m165}
  departure: 9.039
- name: uav7
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-117}
  departure: 9.537
- name: uav8
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-293-m94}
  departure: 10.089
- name: uav9
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-629}
  departure: 10.118
- name: uav10
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-302-m239}
  departure: 10.882
- name: uav11
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-49-m3}
  departure: 11.924
- name: uav12
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-87-m106}
  departure: 12.154
- name: uav13
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-734}
  departure: 13.832
- name: uav14
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-328}
  departure: 14.04
- name: uav15
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-377}
  departure: 14.826
- name: uav16
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-464-m229}
  departure: 14.955
- name: uav17
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-394}
  departure: 15.878
- name: uav18
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-756}
  departure: 16.341
- name: uav19
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-387}
  departure: 17.029
- name: uav20
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-494}
  departure: 19.678
- name: uav21
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-551}
  departure: 20.793
- name: uav22
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-676}
  departure: 21.692
- name: uav23
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-167-m109}
  departure: 24.532
- name: uav24
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-614}
  departure: 26.562
- name: uav25
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-350}
  departure: 27.728
- name: uav26
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-141}
  departure: 28.057
- name: uav27
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-240-m148}
  departure: 29.492
- name: uav28
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-365-m178}
  departure: 29.649
- name: uav29
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-297}
  departure: 38.072
- name: uav30
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-376}
  departure: 38.308
- name: uav31
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-49-m3}
  departure: 40.786
- name: uav32
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-141}
  departure: 42.689
- name: uav33
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-398-m172}
  departure: 43.008
- name: uav34
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-697}
  departure: 44.81
- name: uav35
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-312}
  departure: 44.858
- name: uav36
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-566}
  departure: 46.213
- name: uav37
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-44-m7}
  departure: 47.41
- name: uav38
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-549}
  departure: 47.469
- name: uav39
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-187-m78}
  departure: 48.573
- name: uav40
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-293-m94}
  departure: 52.329
- name: uav41
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-297}
  departure: 53.13
- name: uav42
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-238-m301}
  departure: 53.696
- name: uav43
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-549}
  departure: 54.302
- name: uav44
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-343}
  departure: 55.468
- name: uav45
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-519-m363}
  departure: 55.997
- name: uav46
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-274}
  departure: 56.266
- name: uav47
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-634}
  departure: 57.292
- name: uav48
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-535}
  departure: 58.735
- name: uav49
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-385}
  departure: 59.545
- name: uav50
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-343}
  departure: 61.786
