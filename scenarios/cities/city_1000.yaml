# utm generate demand airspaces/cities/city_voronoi.yaml --uavs 1000 --seed 1 --poisson 1 --r-s 2 --r-a 5 --v-max 10 --l 5
name: city_1000
description: 1000 missions between the 86 vertiports of city_voronoi, Poisson departures at 1/s, seed 1 (utm generate demand)
airspace: ../../airspaces/cities/city_voronoi.yaml
seed: 1
time_limit: 2870
control: {r_s: 2.0, r_a: 5.0}
vehicle: {l: 5.0, v_max: 10.0}
uavs:
- name: uav1
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-264}
  departure: 1.073
- name: uav2
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-394}
  departure: 1.381
- name: uav3
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-779-m435}
  departure: 6.757
- name: uav4
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-546}
  departure: 7.123
- name: uav5
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-275-m162}
  departure: 7.239
- name: uav6
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-208}
  departure: 9.039
- name: uav7
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-493}
  departure: 9.537
- name: uav8
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-240-m148}
  departure: 10.089
- name: uav9
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-743}
  departure: 10.118
- name: uav10
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-338-m115}
  departure: 10.882
- name: uav11
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-343}
  departure: 11.924
- name: uav12
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-97-m15}
  departure: 12.154
- name: uav13
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-200-m54}
  departure: 13.832
- name: uav14
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-428-m203}
  departure: 14.04
- name: uav15
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-543-m272}
  departure: 14.826
- name: uav16
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-423}
  departure: 14.955
- name: uav17
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-591-m313}
  departure: 15.878
- name: uav18
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-531}
  departure: 16.341
- name: uav19
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-447}
  departure: 17.029
- name: uav20
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-280-m86}
  departure: 19.678
- name: uav21
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-469-m221}
  departure: 20.793
- name: uav22
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-293-m94}
  departure: 21.692
- name: uav23
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-519-m363}
  departure: 24.532
- name: uav24
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-153-m96}
  departure: 26.562
- name: uav25
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-443-m276}
  departure: 27.728
- name: uav26
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-377}
  departure: 28.057
- name: uav27
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-428-m203}
  departure: 29.492
- name: uav28
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-629}
  departure: 29.649
- name: uav29
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-117}
  departure: 38.072
- name: uav30
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-153-m96}
  departure: 38.308
- name: uav31
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-208}
  departure: 40.786
- name: uav32
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-206}
  departure: 42.689
- name: uav33
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-443-m276}
  departure: 43.008
- name: uav34
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-326}
  departure: 44.81
- name: uav35
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-614}
  departure: 44.858
- name: uav36
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-302-m239}
  departure: 46.213
- name: uav37
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-547-m311}
  departure: 47.41
- name: uav38
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-756}
  departure: 47.469
- name: uav39
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-591-m313}
  departure: 48.573
- name: uav40
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-44-m7}
  departure: 52.329
- name: uav41
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-547-m311}
  departure: 53.13
- name: uav42
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-207}
  departure: 53.696
- name: uav43
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-240-m148}
  departure: 54.302
- name: uav44
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-274}
  departure: 55.468
- name: uav45
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-535}
  departure: 55.997
- name: uav46
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-87-m106}
  departure: 56.266
- name: uav47
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-383}
  departure: 57.292
- name: uav48
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-201-m49}
  departure: 58.735
- name: uav49
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-531}
  departure: 59.545
- name: uav50
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-241}
  departure: 61.786
- name: uav51
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-454-m218}
  departure: 61.935
- name: uav52
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-160-m23}
  departure: 62.28
- name: uav53
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-629}
  departure: 62.405
- name: uav54
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-566}
  departure: 62.431
- name: uav55
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-240-m148}
  departure: 63.049
- name: uav56
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-520}
  departure: 63.922
- name: uav57
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-744}
  departure: 66.021
- name: uav58
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-83}
  departure: 66.723
- name: uav59
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-187-m78}
  departure: 66.939
- name: uav60
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-327}
  departure: 66.946
- name: uav61
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-264}
  departure: 67.215
- name: uav62
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-207}
  departure: 67.734
- name: uav63
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-477-m232}
  departure: 68.978
- name: uav64
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-236-m135}
  departure: 69.255
- name: uav65
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-377}
  departure: 70.05
- name: uav66
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-634}
  departure: 70.367
- name: uav67
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-302-m239}
  departure: 72.914
- name: uav68
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-240-m148}
  departure: 78.583
- name: uav69
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-377}
  departure: 78.755
- name: uav70
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-564}
  departure: 79.508
- name: uav71
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-49-m3}
  departure: 80.584
- name: uav72
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-494}
  departure: 80.722
- name: uav73
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-549}
  departure: 80.794
- name: uav74
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-737}
  departure: 82.165
- name: uav75
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-464-m229}
  departure: 84.194
- name: uav76
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-494}
  departure: 84.944
- name: uav77
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-387}
  departure: 85.583
- name: uav78
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-744}
  departure: 86.096
- name: uav79
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-676}
  departure: 86.772
- name: uav80
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-196-m44}
  departure: 89.036
- name: uav81
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-464-m229}
  departure: 89.583
- name: uav82
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-385}
  departure: 90.86
- name: uav83
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-566}
  departure: 90.933
- name: uav84
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-160-m23}
  departure: 93.304
- name: uav85
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-477-m232}
  departure: 93.562
- name: uav86
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-141}
  departure: 94.98
- name: uav87
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-493}
  departure: 95.294
- name: uav88
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-394}
  departure: 95.409
- name: uav89
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-140-m193}
  departure: 96.001
- name: uav90
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-676}
  departure: 96.741
- name: uav91
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-744}
  departure: 96.772
- name: uav92
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-564}
  departure: 97.013
- name: uav93
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-423}
  departure: 97.253
- name: uav94
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-394}
  departure: 97.939
- name: uav95
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-469-m221}
  departure: 99.551
- name: uav96
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-264}
  departure: 99.924
- name: uav97
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-97-m15}
  departure: 101.03
- name: uav98
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-327}
  departure: 103.007
- name: uav99
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-97-m15}
  departure: 103.634
- name: uav100
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-531}
  departure: 103.799
- name: uav101
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-629}
  departure: 107.381
- name: uav102
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-469-m221}
  departure: 109.81
- name: uav103
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-328}
  departure: 110.461
- name: uav104
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-370}
  departure: 111.425
- name: uav105
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-376}
  departure: 111.578
- name: uav106
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-377}
  departure: 113.049
- name: uav107
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-200-m54}
  departure: 113.271
- name: uav108
  start: [298.59407796773974, 602.3544848930619]
  route: {origin: vp-531, destination: vp-634}
  departure: 113.566
- name: uav109
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-275-m162}
  departure: 114.448
- name: uav110
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-87-m106}
  departure: 118.217
- name: uav111
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-428-m203}
  departure: 118.466
- name: uav112
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-383}
  departure: 118.838
- name: uav113
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-153-m96}
  departure: 118.966
- name: uav114
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-549}
  departure: 119.321
- name: uav115
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-443-m276}
  departure: 119.558
- name: uav116
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-307}
  departure: 119.917
- name: uav117
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-447}
  departure: 120.934
- name: uav118
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-280-m86}
  departure: 123.749
- name: uav119
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-201-m49}
  departure: 124.353
- name: uav120
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-264}
  departure: 126.718
- name: uav121
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-207}
  departure: 127.507
- name: uav122
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-464-m229}
  departure: 127.975
- name: uav123
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-264}
  departure: 128.051
- name: uav124
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-737}
  departure: 128.368
- name: uav125
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-326}
  departure: 128.937
- name: uav126
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-275-m162}
  departure: 129.689
- name: uav127
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-392-m165}
  departure: 130.902
- name: uav128
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-566}
  departure: 131.655
- name: uav129
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-447}
  departure: 134.311
- name: uav130
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-744}
  departure: 136.267
- name: uav131
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-737}
  departure: 137.628
- name: uav132
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-385}
  departure: 142.095
- name: uav133
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-398-m172}
  departure: 143.422
- name: uav134
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-365-m178}
  departure: 144.662
- name: uav135
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-208}
  departure: 145.235
- name: uav136
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-464-m229}
  departure: 146.254
- name: uav137
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-564}
  departure: 146.373
- name: uav138
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-756}
  departure: 148.34
- name: uav139
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-629}
  departure: 148.446
- name: uav140
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-328}
  departure: 148.531
- name: uav141
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-663-m409}
  departure: 149.664
- name: uav142
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-423}
  departure: 150.587
- name: uav143
  start: [298.59407796773974, 602.3544848930619]
  route: {origin: vp-531, destination: vp-141}
  departure: 150.999
- name: uav144
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-208}
  departure: 152.126
- name: uav145
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-676}
  departure: 153.87
- name: uav146
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-394}
  departure: 154.034
- name: uav147
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-564}
  departure: 156.344
- name: uav148
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-207}
  departure: 157.424
- name: uav149
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-423}
  departure: 158.131
- name: uav150
  start: [298.59407796773974, 602.3544848930619]
  route: {origin: vp-531, destination: vp-634}
  departure: 159.343
- name: uav151
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-240-m148}
  departure: 160.426
- name: uav152
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-387}
  departure: 162.961
- name: uav153
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-370}
  departure: 163.869
- name: uav154
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-428-m203}
  departure: 164.233
- name: uav155
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-454-m218}
  departure: 164.343
- name: uav156
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-392-m165}
  departure: 166.357
- name: uav157
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-377}
  departure: 166.777
- name: uav158
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-140-m193}
  departure: 168.369
- name: uav159
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-564}
  departure: 170.704
- name: uav160
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-141}
  departure: 170.982
- name: uav161
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-376}
  departure: 172.194
- name: uav162
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-327}
  departure: 172.636
- name: uav163
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-454-m218}
  departure: 173.364
- name: uav164
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-326}
  departure: 175.081
- name: uav165
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-338-m115}
  departure: 175.288
- name: uav166
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-744}
  departure: 177.271
- name: uav167
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-779-m435}
  departure: 177.713
- name: uav168
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-236-m135}
  departure: 178.484
- name: uav169
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-338-m115}
  departure: 178.904
- name: uav170
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-167-m109}
  departure: 179.802
- name: uav171
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-543-m272}
  departure: 180.263
- name: uav172
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-387}
  departure: 182.214
- name: uav173
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-466}
  departure: 182.245
- name: uav174
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-328}
  departure: 182.65
- name: uav175
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-365-m178}
  departure: 183.645
- name: uav176
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-311}
  departure: 184.366
- name: uav177
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-141}
  departure: 186.054
- name: uav178
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-546}
  departure: 186.517
- name: uav179
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-697}
  departure: 186.931
- name: uav180
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-547-m311}
  departure: 188.734
- name: uav181
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-141}
  departure: 188.752
- name: uav182
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-697}
  departure: 189.233
- name: uav183
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-377}
  departure: 190.112
- name: uav184
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-208}
  departure: 190.979
- name: uav185
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-338-m115}
  departure: 191.631
- name: uav186
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-274}
  departure: 193.724
- name: uav187
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-311}
  departure: 194.605
- name: uav188
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-494}
  departure: 197.106
- name: uav189
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-493}
  departure: 197.148
- name: uav190
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-140-m193}
  departure: 197.375
- name: uav191
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-423}
  departure: 198.425
- name: uav192
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-338-m115}
  departure: 202.097
- name: uav193
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-326}
  departure: 202.35
- name: uav194
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-238-m301}
  departure: 202.542
- name: uav195
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-477-m232}
  departure: 202.835
- name: uav196
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-328}
  departure: 204.051
- name: uav197
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-400-m170}
  departure: 204.955
- name: uav198
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-117}
  departure: 206.341
- name: uav199
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-383}
  departure: 207.381
- name: uav200
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-443-m276}
  departure: 209.886
- name: uav201
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-208}
  departure: 210.74
- name: uav202
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-275-m162}
  departure: 211.044
- name: uav203
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-117}
  departure: 212.323
- name: uav204
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-350}
  departure: 212.727
- name: uav205
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-423}
  departure: 212.918
- name: uav206
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-676}
  departure: 214.908
- name: uav207
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-87-m106}
  departure: 215.415
- name: uav208
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-44-m7}
  departure: 216.016
- name: uav209
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-376}
  departure: 216.661
- name: uav210
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-531}
  departure: 217.04
- name: uav211
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-49-m3}
  departure: 217.168
- name: uav212
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-365-m178}
  departure: 217.586
- name: uav213
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-423}
  departure: 220.021
- name: uav214
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-629}
  departure: 220.514
- name: uav215
  start: [177.46406362804797, 1884.9267755310564]
  route: {origin: vp-117, destination: vp-547-m311}
  departure: 220.75
- name: uav216
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-494}
  departure: 222.76
- name: uav217
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-591-m313}
  departure: 222.875
- name: uav218
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-208}
  departure: 222.929
- name: uav219
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-428-m203}
  departure: 223.152
- name: uav220
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-275-m162}
  departure: 225.177
- name: uav221
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-328}
  departure: 226.415
- name: uav222
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-201-m49}
  departure: 226.527
- name: uav223
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-238-m301}
  departure: 226.749
- name: uav224
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-779-m435}
  departure: 226.999
- name: uav225
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-196-m44}
  departure: 228.127
- name: uav226
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-264}
  departure: 229.826
- name: uav227
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-447}
  departure: 232.054
- name: uav228
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-549}
  departure: 232.713
- name: uav229
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-264}
  departure: 233.629
- name: uav230
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-75-m28}
  departure: 234.445
- name: uav231
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-370}
  departure: 234.9
- name: uav232
  start: [298.59407796773974, 602.3544848930619]
  route: {origin: vp-531, destination: vp-187-m78}
  departure: 235.676
- name: uav233
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-307}
  departure: 236.607
- name: uav234
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-400-m170}
  departure: 236.632
- name: uav235
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-546}
  departure: 236.805
- name: uav236
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-200-m54}
  departure: 237.806
- name: uav237
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-160-m23}
  departure: 237.867
- name: uav238
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-196-m44}
  departure: 239.26
- name: uav239
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-454-m218}
  departure: 239.725
- name: uav240
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-196-m44}
  departure: 240.91
- name: uav241
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-443-m276}
  departure: 241.398
- name: uav242
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-443-m276}
  departure: 241.552
- name: uav243
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-551}
  departure: 243.987
- name: uav244
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-535}
  departure: 244.591
- name: uav245
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-737}
  departure: 245.089
- name: uav246
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-264}
  departure: 245.131
- name: uav247
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-293-m94}
  departure: 246.058
- name: uav248
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-549}
  departure: 247.931
- name: uav249
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-756}
  departure: 248.291
- name: uav250
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-676}
  departure: 249.118
- name: uav251
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-338-m115}
  departure: 249.14
- name: uav252
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-564}
  departure: 249.323
- name: uav253
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-531}
  departure: 249.364
- name: uav254
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-466}
  departure: 249.972
- name: uav255
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-535}
  departure: 251.025
- name: uav256
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-274}
  departure: 251.922
- name: uav257
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-520}
  departure: 251.974
- name: uav258
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-187-m78}
  departure: 252.064
- name: uav259
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-201-m49}
  departure: 255.59
- name: uav260
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-532}
  departure: 255.77
- name: uav261
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-44-m7}
  departure: 255.854
- name: uav262
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-398-m172}
  departure: 260.029
- name: uav263
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-493}
  departure: 261.424
- name: uav264
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-240-m148}
  departure: 263.132
- name: uav265
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-535}
  departure: 263.14
- name: uav266
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-493}
  departure: 263.239
- name: uav267
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-275-m162}
  departure: 266.584
- name: uav268
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-634}
  departure: 268.46
- name: uav269
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-543-m272}
  departure: 268.514
- name: uav270
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-370}
  departure: 271.067
- name: uav271
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-477-m232}
  departure: 272.688
- name: uav272
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-196-m44}
  departure: 272.933
- name: uav273
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-275-m162}
  departure: 273.177
- name: uav274
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-392-m165}
  departure: 273.812
- name: uav275
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-383}
  departure: 274.079
- name: uav276
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-293-m94}
  departure: 276.438
- name: uav277
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-140-m193}
  departure: 276.957
- name: uav278
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-734}
  departure: 277.068
- name: uav279
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-326}
  departure: 278.017
- name: uav280
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-49-m3}
  departure: 278.62
- name: uav281
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-117}
  departure: 279.846
- name: uav282
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-549}
  departure: 281.07
- name: uav283
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-236-m135}
  departure: 281.624
- name: uav284
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-140-m193}
  departure: 281.925
- name: uav285
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-350}
  departure: 281.949
- name: uav286
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-779-m435}
  departure: 282.042
- name: uav287
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-779-m435}
  departure: 283.535
- name: uav288
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-238-m301}
  departure: 284.009
- name: uav289
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-370}
  departure: 286.242
- name: uav290
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-343}
  departure: 286.611
- name: uav291
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-546}
  departure: 289.307
- name: uav292
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-734}
  departure: 289.331
- name: uav293
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-398-m172}
  departure: 289.609
- name: uav294
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-87-m106}
  departure: 290.107
- name: uav295
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-49-m3}
  departure: 291.476
- name: uav296
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-564}
  departure: 292.089
- name: uav297
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-614}
  departure: 293.682
- name: uav298
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-443-m276}
  departure: 295.267
- name: uav299
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-543-m272}
  departure: 296.538
- name: uav300
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-376}
  departure: 298.579
- name: uav301
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-564}
  departure: 298.72
- name: uav302
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-756}
  departure: 300.515
- name: uav303
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-207}
  departure: 300.765
- name: uav304
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-447}
  departure: 301.963
- name: uav305
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-141}
  departure: 304.008
- name: uav306
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-343}
  departure: 305.166
- name: uav307
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-634}
  departure: 305.915
- name: uav308
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-398-m172}
  departure: 306.081
- name: uav309
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-743}
  departure: 306.475
- name: uav310
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-549}
  departure: 309.382
- name: uav311
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-447}
  departure: 309.679
- name: uav312
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-443-m276}
  departure: 309.946
- name: uav313
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-423}
  departure: 310.21
- name: uav314
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-535}
  departure: 310.338
- name: uav315
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-196-m44}
  departure: 310.529
- name: uav316
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-160-m23}
  departure: 312.884
- name: uav317
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-201-m49}
  departure: 312.891
- name: uav318
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-293-m94}
  departure: 313.191
- name: uav319
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-307}
  departure: 313.266
- name: uav320
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-447}
  departure: 314.638
- name: uav321
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-117}
  departure: 314.858
- name: uav322
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-423}
  departure: 314.961
- name: uav323
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-117}
  departure: 315.131
- name: uav324
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-241}
  departure: 315.517
- name: uav325
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-187-m78}
  departure: 316.918
- name: uav326
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-494}
  departure: 321.205
- name: uav327
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-464-m229}
  departure: 321.587
- name: uav328
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-326}
  departure: 323.055
- name: uav329
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-464-m229}
  departure: 323.374
- name: uav330
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-469-m221}
  departure: 324.154
- name: uav331
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-75-m28}
  departure: 324.285
- name: uav332
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-564}
  departure: 325.111
- name: uav333
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-293-m94}
  departure: 329.536
- name: uav334
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-566}
  departure: 329.602
- name: uav335
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-343}
  departure: 330.58
- name: uav336
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-697}
  departure: 330.776
- name: uav337
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-743}
  departure: 331.054
- name: uav338
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-311}
  departure: 331.502
- name: uav339
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-280-m86}
  departure: 333.081
- name: uav340
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-519-m363}
  departure: 334.186
- name: uav341
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-564}
  departure: 334.816
- name: uav342
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-551}
  departure: 335.869
- name: uav343
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-87-m106}
  departure: 340.138
- name: uav344
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-377}
  departure: 340.619
- name: uav345
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-140-m193}
  departure: 341.072
- name: uav346
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-466}
  departure: 341.567
- name: uav347
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-117}
  departure: 343.067
- name: uav348
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-343}
  departure: 343.319
- name: uav349
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-520}
  departure: 343.422
- name: uav350
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-311}
  departure: 343.914
- name: uav351
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-543-m272}
  departure: 345.428
- name: uav352
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-519-m363}
  departure: 346.813
- name: uav353
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-75-m28}
  departure: 346.923
- name: uav354
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-383}
  departure: 347.813
- name: uav355
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-663-m409}
  departure: 347.924
- name: uav356
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-312}
  departure: 348.193
- name: uav357
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-264}
  departure: 350.261
- name: uav358
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-370}
  departure: 350.59
- name: uav359
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-447}
  departure: 353.567
- name: uav360
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-307}
  departure: 353.653
- name: uav361
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-117}
  departure: 354.514
- name: uav362
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-83}
  departure: 355.153
- name: uav363
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-187-m78}
  departure: 355.56
- name: uav364
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-49-m3}
  departure: 355.612
- name: uav365
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-566}
  departure: 357.018
- name: uav366
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-428-m203}
  departure: 357.229
- name: uav367
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-350}
  departure: 357.496
- name: uav368
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-311}
  departure: 358.488
- name: uav369
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-519-m363}
  departure: 359.854
- name: uav370
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-519-m363}
  departure: 359.916
- name: uav371
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-87-m106}
  departure: 362.413
- name: uav372
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-327}
  departure: 363.938
- name: uav373
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-307}
  departure: 365.586
- name: uav374
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-737}
  departure: 366.114
- name: uav375
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-737}
  departure: 368.518
- name: uav376
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-206}
  departure: 369.351
- name: uav377
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-207}
  departure: 369.635
- name: uav378
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-153-m96}
  departure: 369.685
- name: uav379
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-376}
  departure: 370.39
- name: uav380
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-280-m86}
  departure: 372.314
- name: uav381
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-207}
  departure: 372.858
- name: uav382
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-663-m409}
  departure: 372.965
- name: uav383
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-532}
  departure: 373.293
- name: uav384
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-208}
  departure: 373.797
- name: uav385
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-383}
  departure: 375.411
- name: uav386
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-274}
  departure: 377.2
- name: uav387
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-614}
  departure: 377.704
- name: uav388
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-697}
  departure: 379.219
- name: uav389
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-297}
  departure: 379.483
- name: uav390
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-311}
  departure: 380.304
- name: uav391
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-392-m165}
  departure: 380.661
- name: uav392
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-160-m23}
  departure: 380.845
- name: uav393
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-167-m109}
  departure: 382.846
- name: uav394
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-400-m170}
  departure: 383.718
- name: uav395
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-236-m135}
  departure: 385.574
- name: uav396
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-697}
  departure: 385.633
- name: uav397
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-49-m3}
  departure: 386.138
- name: uav398
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-240-m148}
  departure: 386.185
- name: uav399
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-535}
  departure: 388.079
- name: uav400
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-676}
  departure: 390.595
- name: uav401
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-551}
  departure: 391.624
- name: uav402
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-376}
  departure: 392.837
- name: uav403
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-376}
  departure: 397.885
- name: uav404
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-400-m170}
  departure: 398.409
- name: uav405
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-614}
  departure: 398.552
- name: uav406
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-87-m106}
  departure: 398.621
- name: uav407
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-398-m172}
  departure: 398.658
- name: uav408
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-241}
  departure: 399.568
- name: uav409
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-365-m178}
  departure: 401.556
- name: uav410
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-87-m106}
  departure: 401.588
- name: uav411
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-264}
  departure: 403.377
- name: uav412
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-307}
  departure: 404.253
- name: uav413
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-274}
  departure: 404.779
- name: uav414
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-737}
  departure: 407.558
- name: uav415
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-327}
  departure: 408.163
- name: uav416
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-394}
  departure: 409.637
- name: uav417
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-274}
  departure: 410.026
- name: uav418
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-566}
  departure: 413.43
- name: uav419
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-535}
  departure: 413.766
- name: uav420
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-326}
  departure: 413.85
- name: uav421
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-779-m435}
  departure: 413.953
- name: uav422
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-187-m78}
  departure: 414.521
- name: uav423
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-376}
  departure: 415.026
- name: uav424
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-549}
  departure: 416.913
- name: uav425
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-140-m193}
  departure: 419.026
- name: uav426
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-756}
  departure: 419.584
- name: uav427
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-365-m178}
  departure: 421.219
- name: uav428
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-377}
  departure: 421.648
- name: uav429
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-208}
  departure: 421.856
- name: uav430
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-477-m232}
  departure: 422.268
- name: uav431
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-383}
  departure: 422.385
- name: uav432
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-338-m115}
  departure: 423.2
- name: uav433
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-454-m218}
  departure: 423.322
- name: uav434
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-494}
  departure: 423.347
- name: uav435
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-564}
  departure: 426.501
- name: uav436
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-44-m7}
  departure: 427.006
- name: uav437
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-350}
  departure: 427.997
- name: uav438
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-385}
  departure: 430.296
- name: uav439
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-140-m193}
  departure: 430.559
- name: uav440
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-464-m229}
  departure: 430.657
- name: uav441
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-743}
  departure: 431.239
- name: uav442
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-141}
  departure: 433.868
- name: uav443
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-141}
  departure: 434.104
- name: uav444
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-207}
  departure: 436.224
- name: uav445
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-377}
  departure: 436.588
- name: uav446
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-297}
  departure: 437.837
- name: uav447
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-83}
  departure: 439.693
- name: uav448
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-326}
  departure: 443.111
- name: uav449
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-743}
  departure: 443.113
- name: uav450
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-338-m115}
  departure: 443.502
- name: uav451
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-494}
  departure: 446.291
- name: uav452
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-280-m86}
  departure: 446.842
- name: uav453
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-240-m148}
  departure: 447.33
- name: uav454
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-153-m96}
  departure: 447.869
- name: uav455
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-385}
  departure: 448.579
- name: uav456
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-208}
  departure: 449.981
- name: uav457
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-201-m49}
  departure: 450.508
- name: uav458
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-697}
  departure: 451.257
- name: uav459
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-117}
  departure: 452.702
- name: uav460
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-566}
  departure: 454.727
- name: uav461
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-44-m7}
  departure: 456.491
- name: uav462
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-236-m135}
  departure: 457.326
- name: uav463
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-385}
  departure: 458.521
- name: uav464
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-466}
  departure: 459.009
- name: uav465
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-377}
  departure: 459.747
- name: uav466
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-238-m301}
  departure: 462.203
- name: uav467
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-338-m115}
  departure: 463.965
- name: uav468
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-520}
  departure: 464.1
- name: uav469
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-398-m172}
  departure: 464.919
- name: uav470
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-83}
  departure: 467.603
- name: uav471
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-141}
  departure: 470.534
- name: uav472
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-376}
  departure: 470.72
- name: uav473
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-454-m218}
  departure: 471.207
- name: uav474
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-469-m221}
  departure: 471.27
- name: uav475
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-365-m178}
  departure: 472.21
- name: uav476
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-343}
  departure: 474.276
- name: uav477
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-153-m96}
  departure: 474.365
- name: uav478
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-551}
  departure: 474.431
- name: uav479
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-564}
  departure: 474.586
- name: uav480
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-350}
  departure: 475.182
- name: uav481
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-280-m86}
  departure: 475.938
- name: uav482
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-377}
  departure: 476.614
- name: uav483
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-387}
  departure: 477.247
- name: uav484
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-531}
  departure: 478.407
- name: uav485
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-520}
  departure: 478.88
- name: uav486
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-206}
  departure: 479.653
- name: uav487
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-629}
  departure: 480.873
- name: uav488
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-547-m311}
  departure: 481.034
- name: uav489
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-238-m301}
  departure: 482.051
- name: uav490
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-207}
  departure: 482.121
- name: uav491
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-240-m148}
  departure: 482.184
- name: uav492
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-443-m276}
  departure: 482.252
- name: uav493
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-520}
  departure: 483.439
- name: uav494
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-97-m15}
  departure: 483.55
- name: uav495
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-546}
  departure: 484.391
- name: uav496
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-97-m15}
  departure: 484.638
- name: uav497
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-370}
  departure: 485.715
- name: uav498
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-196-m44}
  departure: 486.164
- name: uav499
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-350}
  departure: 486.3
- name: uav500
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-566}
  departure: 486.555
- name: uav501
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-376}
  departure: 487.065
- name: uav502
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-532}
  departure: 487.331
- name: uav503
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-49-m3}
  departure: 488.092
- name: uav504
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-206}
  departure: 489.34
- name: uav505
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-160-m23}
  departure: 489.979
- name: uav506
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-743}
  departure: 493.079
- name: uav507
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-385}
  departure: 494.809
- name: uav508
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-394}
  departure: 497.208
- name: uav509
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-543-m272}
  departure: 498.161
- name: uav510
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-469-m221}
  departure: 498.537
- name: uav511
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-117}
  departure: 499.705
- name: uav512
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-87-m106}
  departure: 500.324
- name: uav513
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-614}
  departure: 500.836
- name: uav514
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-549}
  departure: 500.938
- name: uav515
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-200-m54}
  departure: 502.269
- name: uav516
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-365-m178}
  departure: 502.707
- name: uav517
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-377}
  departure: 504.104
- name: uav518
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-400-m170}
  departure: 504.59
- name: uav519
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-117}
  departure: 505.729
- name: uav520
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-493}
  departure: 506.404
- name: uav521
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-328}
  departure: 507.658
- name: uav522
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-398-m172}
  departure: 510.445
- name: uav523
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-743}
  departure: 510.483
- name: uav524
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-117}
  departure: 511.6
- name: uav525
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-634}
  departure: 517.72
- name: uav526
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-327}
  departure: 518.617
- name: uav527
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-543-m272}
  departure: 520.049
- name: uav528
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-343}
  departure: 520.589
- name: uav529
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-240-m148}
  departure: 520.861
- name: uav530
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-394}
  departure: 522.483
- name: uav531
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-734}
  departure: 525.869
- name: uav532
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-311}
  departure: 526.604
- name: uav533
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-543-m272}
  departure: 529.092
- name: uav534
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-744}
  departure: 529.369
- name: uav535
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-676}
  departure: 530.382
- name: uav536
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-737}
  departure: 531.292
- name: uav537
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-365-m178}
  departure: 531.357
- name: uav538
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-547-m311}
  departure: 531.426
- name: uav539
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-200-m54}
  departure: 533.316
- name: uav540
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-377}
  departure: 535.252
- name: uav541
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-493}
  departure: 535.353
- name: uav542
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-549}
  departure: 535.466
- name: uav543
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-464-m229}
  departure: 536.172
- name: uav544
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-75-m28}
  departure: 537.249
- name: uav545
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-206}
  departure: 538.208
- name: uav546
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-293-m94}
  departure: 538.339
- name: uav547
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-737}
  departure: 538.503
- name: uav548
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-338-m115}
  departure: 538.697
- name: uav549
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-311}
  departure: 538.915
- name: uav550
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-464-m229}
  departure: 539.021
- name: uav551
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-428-m203}
  departure: 540.51
- name: uav552
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-566}
  departure: 541.505
- name: uav553
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-543-m272}
  departure: 541.611
- name: uav554
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-153-m96}
  departure: 541.754
- name: uav555
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-466}
  departure: 542.228
- name: uav556
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-141}
  departure: 543.619
- name: uav557
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-200-m54}
  departure: 544.01
- name: uav558
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-385}
  departure: 544.22
- name: uav559
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-756}
  departure: 546.073
- name: uav560
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-240-m148}
  departure: 547.399
- name: uav561
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-377}
  departure: 548.03
- name: uav562
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-428-m203}
  departure: 549.994
- name: uav563
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-141}
  departure: 550.62
- name: uav564
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-520}
  departure: 550.843
- name: uav565
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-423}
  departure: 551.807
- name: uav566
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-307}
  departure: 552.564
- name: uav567
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-201-m49}
  departure: 554.536
- name: uav568
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-207}
  departure: 555.103
- name: uav569
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-207}
  departure: 555.281
- name: uav570
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-207}
  departure: 556.352
- name: uav571
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-83}
  departure: 560.55
- name: uav572
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-394}
  departure: 561.739
- name: uav573
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-44-m7}
  departure: 562.265
- name: uav574
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-338-m115}
  departure: 563.95
- name: uav575
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-447}
  departure: 564.593
- name: uav576
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-744}
  departure: 564.699
- name: uav577
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-591-m313}
  departure: 565.364
- name: uav578
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-365-m178}
  departure: 566.521
- name: uav579
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-328}
  departure: 567.127
- name: uav580
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-75-m28}
  departure: 568.815
- name: uav581
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-531}
  departure: 569.02
- name: uav582
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-264}
  departure: 569.825
- name: uav583
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-206}
  departure: 569.943
- name: uav584
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-532}
  departure: 570.165
- name: uav585
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-207}
  departure: 570.245
- name: uav586
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-49-m3}
  departure: 570.911
- name: uav587
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-274}
  departure: 571.763
- name: uav588
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-394}
  departure: 571.951
- name: uav589
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-454-m218}
  departure: 572.191
- name: uav590
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-377}
  departure: 572.936
- name: uav591
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-328}
  departure: 573.206
- name: uav592
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-394}
  departure: 573.976
- name: uav593
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-385}
  departure: 574.865
- name: uav594
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-238-m301}
  departure: 575.321
- name: uav595
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-493}
  departure: 578.519
- name: uav596
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-328}
  departure: 578.958
- name: uav597
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-338-m115}
  departure: 581.582
- name: uav598
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-477-m232}
  departure: 583.167
- name: uav599
  start: [1011.0265443231591, 170.13417345287326]
  route: {origin: vp-365-m178, destination: vp-477-m232}
  departure: 585.227
- name: uav600
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-477-m232}
  departure: 586.369
- name: uav601
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-779-m435}
  departure: 586.394
- name: uav602
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-383}
  departure: 586.643
- name: uav603
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-466}
  departure: 590.037
- name: uav604
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-551}
  departure: 593.027
- name: uav605
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-241}
  departure: 596.357
- name: uav606
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-207}
  departure: 596.361
- name: uav607
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-241}
  departure: 596.692
- name: uav608
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-466}
  departure: 599.053
- name: uav609
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-200-m54}
  departure: 599.385
- name: uav610
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-551}
  departure: 599.503
- name: uav611
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-280-m86}
  departure: 600.093
- name: uav612
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-591-m313}
  departure: 600.698
- name: uav613
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-280-m86}
  departure: 601.511
- name: uav614
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-141}
  departure: 601.628
- name: uav615
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-676}
  departure: 603.32
- name: uav616
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-447}
  departure: 604.534
- name: uav617
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-196-m44}
  departure: 604.85
- name: uav618
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-564}
  departure: 605.269
- name: uav619
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-737}
  departure: 607.549
- name: uav620
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-551}
  departure: 608.008
- name: uav621
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-564}
  departure: 608.292
- name: uav622
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-519-m363}
  departure: 608.491
- name: uav623
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-466}
  departure: 609.298
- name: uav624
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-532}
  departure: 610.376
- name: uav625
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-400-m170}
  departure: 611.05
- name: uav626
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-297}
  departure: 612.818
- name: uav627
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-697}
  departure: 613.321
- name: uav628
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-297}
  departure: 613.473
- name: uav629
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-779-m435}
  departure: 614.758
- name: uav630
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-187-m78}
  departure: 617.263
- name: uav631
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-160-m23}
  departure: 618.831
- name: uav632
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-236-m135}
  departure: 619.771
- name: uav633
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-44-m7}
  departure: 620.128
- name: uav634
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-343}
  departure: 620.98
- name: uav635
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-280-m86}
  departure: 621.18
- name: uav636
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-343}
  departure: 621.514
- name: uav637
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-311}
  departure: 627.726
- name: uav638
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-207}
  departure: 627.928
- name: uav639
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-376}
  departure: 628.662
- name: uav640
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-376}
  departure: 630.199
- name: uav641
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-365-m178}
  departure: 630.582
- name: uav642
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-350}
  departure: 631.906
- name: uav643
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-400-m170}
  departure: 632.461
- name: uav644
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-566}
  departure: 637.948
- name: uav645
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-297}
  departure: 638.732
- name: uav646
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-117}
  departure: 641.767
- name: uav647
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-207}
  departure: 643.82
- name: uav648
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-201-m49}
  departure: 644.395
- name: uav649
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-370}
  departure: 644.816
- name: uav650
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-208}
  departure: 646.615
- name: uav651
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-756}
  departure: 648.84
- name: uav652
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-469-m221}
  departure: 649.224
- name: uav653
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-634}
  departure: 649.892
- name: uav654
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-187-m78}
  departure: 650.361
- name: uav655
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-75-m28}
  departure: 651.009
- name: uav656
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-350}
  departure: 651.942
- name: uav657
  start: [1401.4506475607845, 1612.0626126835132]
  route: {origin: vp-676, destination: vp-370}
  departure: 652.459
- name: uav658
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-312}
  departure: 653.2
- name: uav659
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-238-m301}
  departure: 654.31
- name: uav660
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-297}
  departure: 655.82
- name: uav661
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-464-m229}
  departure: 659.133
- name: uav662
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-469-m221}
  departure: 660.518
- name: uav663
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-697}
  departure: 662.16
- name: uav664
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-443-m276}
  departure: 662.753
- name: uav665
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-208}
  departure: 663.857
- name: uav666
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-454-m218}
  departure: 665.233
- name: uav667
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-464-m229}
  departure: 665.527
- name: uav668
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-338-m115}
  departure: 669.533
- name: uav669
  start: [1593.7640083389201, 1729.8031687481348]
  route: {origin: vp-779-m435, destination: vp-398-m172}
  departure: 670.583
- name: uav670
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-153-m96}
  departure: 671.838
- name: uav671
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-531}
  departure: 672.813
- name: uav672
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-207}
  departure: 672.97
- name: uav673
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-236-m135}
  departure: 675.724
- name: uav674
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-697}
  departure: 676.295
- name: uav675
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-464-m229}
  departure: 676.642
- name: uav676
  start: [177.46406362804797, 1884.9267755310564]
  route: {origin: vp-117, destination: vp-377}
  departure: 676.696
- name: uav677
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-377}
  departure: 677.672
- name: uav678
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-238-m301}
  departure: 678.027
- name: uav679
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-196-m44}
  departure: 678.278
- name: uav680
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-328}
  departure: 678.365
- name: uav681
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-49-m3}
  departure: 678.397
- name: uav682
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-75-m28}
  departure: 678.449
- name: uav683
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-241}
  departure: 679.753
- name: uav684
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-443-m276}
  departure: 679.802
- name: uav685
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-328}
  departure: 679.845
- name: uav686
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-293-m94}
  departure: 680.084
- name: uav687
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-734}
  departure: 681.347
- name: uav688
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-398-m172}
  departure: 681.653
- name: uav689
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-241}
  departure: 681.865
- name: uav690
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-350}
  departure: 682.482
- name: uav691
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-376}
  departure: 683.748
- name: uav692
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-423}
  departure: 685.307
- name: uav693
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-238-m301}
  departure: 687.273
- name: uav694
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-443-m276}
  departure: 687.965
- name: uav695
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-535}
  departure: 688.458
- name: uav696
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-428-m203}
  departure: 688.863
- name: uav697
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-744}
  departure: 689.039
- name: uav698
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-520}
  departure: 690.44
- name: uav699
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-469-m221}
  departure: 692.183
- name: uav700
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-167-m109}
  departure: 693.286
- name: uav701
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-744}
  departure: 693.688
- name: uav702
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-400-m170}
  departure: 695.345
- name: uav703
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-280-m86}
  departure: 695.544
- name: uav704
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-464-m229}
  departure: 697.092
- name: uav705
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-83}
  departure: 698.061
- name: uav706
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-454-m218}
  departure: 698.447
- name: uav707
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-196-m44}
  departure: 698.62
- name: uav708
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-779-m435}
  departure: 700.774
- name: uav709
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-532}
  departure: 700.891
- name: uav710
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-428-m203}
  departure: 701.257
- name: uav711
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-207}
  departure: 702.31
- name: uav712
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-302-m239}
  departure: 703.392
- name: uav713
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-280-m86}
  departure: 703.521
- name: uav714
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-87-m106}
  departure: 703.992
- name: uav715
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-87-m106}
  departure: 704.236
- name: uav716
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-140-m193}
  departure: 704.854
- name: uav717
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-546}
  departure: 705.29
- name: uav718
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-546}
  departure: 706.421
- name: uav719
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-117}
  departure: 708.81
- name: uav720
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-293-m94}
  departure: 709.865
- name: uav721
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-241}
  departure: 709.946
- name: uav722
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-520}
  departure: 711.072
- name: uav723
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-75-m28}
  departure: 711.64
- name: uav724
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-241}
  departure: 711.923
- name: uav725
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-387}
  departure: 714.145
- name: uav726
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-241}
  departure: 715.433
- name: uav727
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-187-m78}
  departure: 715.46
- name: uav728
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-400-m170}
  departure: 717.997
- name: uav729
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-466}
  departure: 722.209
- name: uav730
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-75-m28}
  departure: 722.327
- name: uav731
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-531}
  departure: 723.656
- name: uav732
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-493}
  departure: 724.026
- name: uav733
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-546}
  departure: 724.594
- name: uav734
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-400-m170}
  departure: 725.262
- name: uav735
  start: [1273.7870593145992, 1191.9876970243688]
  route: {origin: vp-494, destination: vp-160-m23}
  departure: 725.607
- name: uav736
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-387}
  departure: 727.172
- name: uav737
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-443-m276}
  departure: 727.402
- name: uav738
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-200-m54}
  departure: 727.86
- name: uav739
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-206}
  departure: 728.505
- name: uav740
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-383}
  departure: 729.257
- name: uav741
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-274}
  departure: 731.238
- name: uav742
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-328}
  departure: 731.94
- name: uav743
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-387}
  departure: 732.897
- name: uav744
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-338-m115}
  departure: 732.933
- name: uav745
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-343}
  departure: 733.394
- name: uav746
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-206}
  departure: 735.493
- name: uav747
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-629}
  departure: 737.569
- name: uav748
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-240-m148}
  departure: 737.827
- name: uav749
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-400-m170}
  departure: 740.23
- name: uav750
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-394}
  departure: 740.986
- name: uav751
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-634}
  departure: 742.614
- name: uav752
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-207}
  departure: 744.069
- name: uav753
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-200-m54}
  departure: 744.209
- name: uav754
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-392-m165}
  departure: 744.214
- name: uav755
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-566}
  departure: 745.588
- name: uav756
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-370}
  departure: 750.187
- name: uav757
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-428-m203}
  departure: 750.61
- name: uav758
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-398-m172}
  departure: 750.807
- name: uav759
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-464-m229}
  departure: 751.211
- name: uav760
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-400-m170}
  departure: 752.953
- name: uav761
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-423}
  departure: 754.997
- name: uav762
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-493}
  departure: 755.363
- name: uav763
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-520}
  departure: 758.239
- name: uav764
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-697}
  departure: 760.207
- name: uav765
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-307}
  departure: 760.612
- name: uav766
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-117}
  departure: 761.178
- name: uav767
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-44-m7}
  departure: 767.113
- name: uav768
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-208}
  departure: 768.735
- name: uav769
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-566}
  departure: 769.645
- name: uav770
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-141}
  departure: 774.637
- name: uav771
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-196-m44}
  departure: 776.482
- name: uav772
  start: [1238.3332714620599, 1529.1453156545597]
  route: {origin: vp-744, destination: vp-734}
  departure: 776.691
- name: uav773
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-97-m15}
  departure: 777.927
- name: uav774
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-551}
  departure: 779.242
- name: uav775
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-543-m272}
  departure: 779.288
- name: uav776
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-743}
  departure: 780.486
- name: uav777
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-160-m23}
  departure: 785.522
- name: uav778
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-196-m44}
  departure: 786.443
- name: uav779
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-566}
  departure: 786.457
- name: uav780
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-464-m229}
  departure: 788.012
- name: uav781
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-141}
  departure: 788.903
- name: uav782
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-535}
  departure: 794.656
- name: uav783
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-493}
  departure: 795.608
- name: uav784
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-566}
  departure: 795.87
- name: uav785
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-201-m49}
  departure: 797.841
- name: uav786
  start: [1630.675420953872, 551.6162275654773]
  route: {origin: vp-328, destination: vp-87-m106}
  departure: 798.684
- name: uav787
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-274}
  departure: 800.282
- name: uav788
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-201-m49}
  departure: 800.41
- name: uav789
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-160-m23}
  departure: 801.669
- name: uav790
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-549}
  departure: 802.294
- name: uav791
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-167-m109}
  departure: 802.697
- name: uav792
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-365-m178}
  departure: 803.026
- name: uav793
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-302-m239}
  departure: 804.05
- name: uav794
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-140-m193}
  departure: 804.151
- name: uav795
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-264}
  departure: 804.779
- name: uav796
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-326}
  departure: 805.775
- name: uav797
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-153-m96}
  departure: 805.887
- name: uav798
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-591-m313}
  departure: 806.133
- name: uav799
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-743}
  departure: 807.429
- name: uav800
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-160-m23}
  departure: 808.457
- name: uav801
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-428-m203}
  departure: 809.2
- name: uav802
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-535}
  departure: 809.816
- name: uav803
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-756}
  departure: 810.309
- name: uav804
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-196-m44}
  departure: 811.265
- name: uav805
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-744}
  departure: 811.964
- name: uav806
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-756}
  departure: 811.985
- name: uav807
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-466}
  departure: 814.789
- name: uav808
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-400-m170}
  departure: 816.428
- name: uav809
  start: [349.0139858202497, 515.4264629834308]
  route: {origin: vp-532, destination: vp-743}
  departure: 818.102
- name: uav810
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-241}
  departure: 818.579
- name: uav811
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-297}
  departure: 824.017
- name: uav812
  start: [790.0262892382187, 1345.4031690660386]
  route: {origin: vp-275-m162, destination: vp-734}
  departure: 825.233
- name: uav813
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-734}
  departure: 825.603
- name: uav814
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-551}
  departure: 827.753
- name: uav815
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-75-m28}
  departure: 827.778
- name: uav816
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-634}
  departure: 828.144
- name: uav817
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-376}
  departure: 828.533
- name: uav818
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-549}
  departure: 828.589
- name: uav819
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-566}
  departure: 828.777
- name: uav820
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-365-m178}
  departure: 828.962
- name: uav821
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-443-m276}
  departure: 829.454
- name: uav822
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-743}
  departure: 829.934
- name: uav823
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-743}
  departure: 830.486
- name: uav824
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-141}
  departure: 831.925
- name: uav825
  start: [177.46406362804797, 1884.9267755310564]
  route: {origin: vp-117, destination: vp-744}
  departure: 832.863
- name: uav826
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-201-m49}
  departure: 833.868
- name: uav827
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-377}
  departure: 834.315
- name: uav828
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-293-m94}
  departure: 838.732
- name: uav829
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-141}
  departure: 838.77
- name: uav830
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-387}
  departure: 839.668
- name: uav831
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-207}
  departure: 840.165
- name: uav832
  start: [1231.8043874250577, 644.2759939686117]
  route: {origin: vp-264, destination: vp-428-m203}
  departure: 840.193
- name: uav833
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-591-m313}
  departure: 840.365
- name: uav834
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-280-m86}
  departure: 840.766
- name: uav835
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-394}
  departure: 840.787
- name: uav836
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-293-m94}
  departure: 842.124
- name: uav837
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-532}
  departure: 842.27
- name: uav838
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-531}
  departure: 842.349
- name: uav839
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-454-m218}
  departure: 842.433
- name: uav840
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-443-m276}
  departure: 842.963
- name: uav841
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-385}
  departure: 843.104
- name: uav842
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-328}
  departure: 844.351
- name: uav843
  start: [1228.6552712676025, 1026.188448587534]
  route: {origin: vp-140-m193, destination: vp-200-m54}
  departure: 846.982
- name: uav844
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-531}
  departure: 847.322
- name: uav845
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-241}
  departure: 850.43
- name: uav846
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-614}
  departure: 851.376
- name: uav847
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-206}
  departure: 851.576
- name: uav848
  start: [166.62215719590432, 290.01579797212503]
  route: {origin: vp-307, destination: vp-75-m28}
  departure: 851.615
- name: uav849
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-387}
  departure: 852.345
- name: uav850
  start: [553.8859818452981, 1619.4029550369319]
  route: {origin: vp-547-m311, destination: vp-307}
  departure: 852.603
- name: uav851
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-566}
  departure: 853.28
- name: uav852
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-398-m172}
  departure: 853.631
- name: uav853
  start: [94.62157414072325, 283.0771460575355]
  route: {origin: vp-153-m96, destination: vp-376}
  departure: 854.456
- name: uav854
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-236-m135}
  departure: 856.004
- name: uav855
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-756}
  departure: 857.49
- name: uav856
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-264}
  departure: 857.519
- name: uav857
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-307}
  departure: 858.117
- name: uav858
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-206}
  departure: 858.311
- name: uav859
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-469-m221}
  departure: 860.04
- name: uav860
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-535}
  departure: 860.256
- name: uav861
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-469-m221}
  departure: 860.325
- name: uav862
  start: [1860.6185811546893, 681.5128010112999]
  route: {origin: vp-338-m115, destination: vp-532}
  departure: 860.771
- name: uav863
  start: [766.2665592103654, 1469.2683765216354]
  route: {origin: vp-387, destination: vp-75-m28}
  departure: 861.486
- name: uav864
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-591-m313}
  departure: 863.863
- name: uav865
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-238-m301}
  departure: 865.271
- name: uav866
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-494}
  departure: 866.482
- name: uav867
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-196-m44}
  departure: 867.799
- name: uav868
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-275-m162}
  departure: 868.553
- name: uav869
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-697}
  departure: 869.4
- name: uav870
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-274}
  departure: 870.082
- name: uav871
  start: [1631.2312389851295, 639.489418785129]
  route: {origin: vp-326, destination: vp-614}
  departure: 871.186
- name: uav872
  start: [1002.8515847191485, 1753.2406169287522]
  route: {origin: vp-297, destination: vp-44-m7}
  departure: 871.846
- name: uav873
  start: [919.9082274477612, 1132.0670384658117]
  route: {origin: vp-280-m86, destination: vp-370}
  departure: 872.392
- name: uav874
  start: [1728.756988169858, 1243.0945987087057]
  route: {origin: vp-519-m363, destination: vp-634}
  departure: 872.435
- name: uav875
  start: [1540.5102634340856, 557.8644008633635]
  route: {origin: vp-423, destination: vp-564}
  departure: 872.451
- name: uav876
  start: [1501.071900794475, 209.48847159940948]
  route: {origin: vp-75-m28, destination: vp-392-m165}
  departure: 872.99
- name: uav877
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-564}
  departure: 873.759
- name: uav878
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-343}
  departure: 876.901
- name: uav879
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-153-m96}
  departure: 877.118
- name: uav880
  start: [519.9136587301999, 80.49883265471354]
  route: {origin: vp-398-m172, destination: vp-494}
  departure: 877.356
- name: uav881
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-206}
  departure: 880.794
- name: uav882
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-207}
  departure: 882.536
- name: uav883
  start: [409.72502472729184, 516.2380309012372]
  route: {origin: vp-370, destination: vp-327}
  departure: 886.667
- name: uav884
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-535}
  departure: 890.002
- name: uav885
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-383}
  departure: 890.436
- name: uav886
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-140-m193}
  departure: 890.885
- name: uav887
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-454-m218}
  departure: 891.073
- name: uav888
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-327}
  departure: 892.623
- name: uav889
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-477-m232}
  departure: 893.514
- name: uav890
  start: [312.9394188511501, 1297.850046056933]
  route: {origin: vp-200-m54, destination: vp-551}
  departure: 893.612
- name: uav891
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-97-m15}
  departure: 895.604
- name: uav892
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-477-m232}
  departure: 895.877
- name: uav893
  start: [803.1559899183355, 706.3174901050628]
  route: {origin: vp-376, destination: vp-240-m148}
  departure: 898.488
- name: uav894
  start: [177.46406362804797, 1884.9267755310564]
  route: {origin: vp-117, destination: vp-97-m15}
  departure: 898.772
- name: uav895
  start: [426.49330751066486, 73.88087783710426]
  route: {origin: vp-400-m170, destination: vp-535}
  departure: 899.41
- name: uav896
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-519-m363}
  departure: 901.018
- name: uav897
  start: [1611.734509083454, 1342.3834247424445]
  route: {origin: vp-734, destination: vp-663-m409}
  departure: 901.537
- name: uav898
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-387}
  departure: 902.293
- name: uav899
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-307}
  departure: 902.848
- name: uav900
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-634}
  departure: 903.048
- name: uav901
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-370}
  departure: 904.417
- name: uav902
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-697}
  departure: 905.184
- name: uav903
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-160-m23}
  departure: 905.938
- name: uav904
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-275-m162}
  departure: 908.204
- name: uav905
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-326}
  departure: 910.34
- name: uav906
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-311}
  departure: 911.168
- name: uav907
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-779-m435}
  departure: 911.674
- name: uav908
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-274}
  departure: 912.495
- name: uav909
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-566}
  departure: 913.026
- name: uav910
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-385}
  departure: 913.469
- name: uav911
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-312}
  departure: 913.516
- name: uav912
  start: [816.3236475652169, 875.2862429713027]
  route: {origin: vp-566, destination: vp-614}
  departure: 915.223
- name: uav913
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-469-m221}
  departure: 916.139
- name: uav914
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-275-m162}
  departure: 918.558
- name: uav915
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-394}
  departure: 919.344
- name: uav916
  start: [1589.7114242345892, 776.9467358937081]
  route: {origin: vp-83, destination: vp-734}
  departure: 919.68
- name: uav917
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-338-m115}
  departure: 920.286
- name: uav918
  start: [1041.7462857290084, 1585.0954156858015]
  route: {origin: vp-634, destination: vp-160-m23}
  departure: 923.486
- name: uav919
  start: [1939.9705732122068, 338.9408137667053]
  route: {origin: vp-311, destination: vp-520}
  departure: 923.555
- name: uav920
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-238-m301}
  departure: 923.996
- name: uav921
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-160-m23}
  departure: 925.29
- name: uav922
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-546}
  departure: 925.885
- name: uav923
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-280-m86}
  departure: 929.365
- name: uav924
  start: [1044.6613460949168, 1487.2681390757405]
  route: {origin: vp-274, destination: vp-737}
  departure: 929.838
- name: uav925
  start: [368.2325709109354, 670.805880996007]
  route: {origin: vp-629, destination: vp-464-m229}
  departure: 930.945
- name: uav926
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-343}
  departure: 931.579
- name: uav927
  start: [434.99358161247596, 1582.5713478882747]
  route: {origin: vp-551, destination: vp-549}
  departure: 932.187
- name: uav928
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-663-m409}
  departure: 932.379
- name: uav929
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-274}
  departure: 932.73
- name: uav930
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-200-m54}
  departure: 933.32
- name: uav931
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-160-m23}
  departure: 937.744
- name: uav932
  start: [808.4175445020404, 1259.1035006890738]
  route: {origin: vp-466, destination: vp-447}
  departure: 939.408
- name: uav933
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-293-m94}
  departure: 940.781
- name: uav934
  start: [1980.7507171266138, 1476.693761898292]
  route: {origin: vp-477-m232, destination: vp-97-m15}
  departure: 940.804
- name: uav935
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-365-m178}
  departure: 943.445
- name: uav936
  start: [286.9789533017739, 46.57468338201015]
  route: {origin: vp-591-m313, destination: vp-392-m165}
  departure: 943.659
- name: uav937
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-297}
  departure: 944.154
- name: uav938
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-307}
  departure: 945.296
- name: uav939
  start: [1290.5652179186482, 1499.7313791637966]
  route: {origin: vp-743, destination: vp-293-m94}
  departure: 946.645
- name: uav940
  start: [1062.2697658347467, 320.75517878801276]
  route: {origin: vp-564, destination: vp-466}
  departure: 948.118
- name: uav941
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-350}
  departure: 950.809
- name: uav942
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-238-m301}
  departure: 950.828
- name: uav943
  start: [643.9345837497469, 178.16571723773194]
  route: {origin: vp-697, destination: vp-297}
  departure: 951.435
- name: uav944
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-634}
  departure: 951.563
- name: uav945
  start: [278.44444430399807, 1525.4568159058463]
  route: {origin: vp-350, destination: vp-383}
  departure: 952.311
- name: uav946
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-383}
  departure: 953.126
- name: uav947
  start: [1610.1393832038934, 582.5797332714639]
  route: {origin: vp-327, destination: vp-734}
  departure: 954.861
- name: uav948
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-297}
  departure: 956.539
- name: uav949
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-464-m229}
  departure: 956.588
- name: uav950
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-370}
  departure: 957.596
- name: uav951
  start: [1978.2304199085793, 870.0466815940053]
  route: {origin: vp-196-m44, destination: vp-663-m409}
  departure: 958.407
- name: uav952
  start: [1962.172461601518, 521.1350056764722]
  route: {origin: vp-87-m106, destination: vp-392-m165}
  departure: 958.851
- name: uav953
  start: [402.5224609236701, 1283.6320392379687]
  route: {origin: vp-394, destination: vp-428-m203}
  departure: 959.449
- name: uav954
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-153-m96}
  departure: 962.038
- name: uav955
  start: [1731.8311590937612, 1377.8217551407222]
  route: {origin: vp-737, destination: vp-200-m54}
  departure: 962.744
- name: uav956
  start: [1148.699157657933, 1275.3304778411352]
  route: {origin: vp-464-m229, destination: vp-328}
  departure: 965.559
- name: uav957
  start: [1992.3322921289914, 283.0015679372033]
  route: {origin: vp-312, destination: vp-200-m54}
  departure: 966.182
- name: uav958
  start: [1393.4563640435308, 1253.8381308831226]
  route: {origin: vp-302-m239, destination: vp-447}
  departure: 966.592
- name: uav959
  start: [114.95923280240709, 881.2457039532566]
  route: {origin: vp-49-m3, destination: vp-350}
  departure: 968.641
- name: uav960
  start: [552.9531765509261, 1266.3648135456315]
  route: {origin: vp-392-m165, destination: vp-634}
  departure: 968.776
- name: uav961
  start: [53.86895124537237, 1026.9581574945605]
  route: {origin: vp-44-m7, destination: vp-634}
  departure: 969.62
- name: uav962
  start: [738.5158016172593, 675.8205397556271]
  route: {origin: vp-377, destination: vp-370}
  departure: 969.938
- name: uav963
  start: [655.1729971700879, 519.2434391469769]
  route: {origin: vp-240-m148, destination: vp-423}
  departure: 970.258
- name: uav964
  start: [1728.934001746488, 771.3878983230634]
  route: {origin: vp-167-m109, destination: vp-428-m203}
  departure: 970.516
- name: uav965
  start: [1863.893824696041, 1494.909543778744]
  route: {origin: vp-520, destination: vp-338-m115}
  departure: 973.278
- name: uav966
  start: [371.4892019877807, 166.92111357822088]
  route: {origin: vp-208, destination: vp-97-m15}
  departure: 973.301
- name: uav967
  start: [910.6930458929949, 1233.554475415734]
  route: {origin: vp-469-m221, destination: vp-535}
  departure: 975.076
- name: uav968
  start: [727.6564485267445, 1619.7536381380387]
  route: {origin: vp-454-m218, destination: vp-477-m232}
  departure: 976.532
- name: uav969
  start: [1751.4461207489671, 924.3136458644434]
  route: {origin: vp-343, destination: vp-328}
  departure: 977.923
- name: uav970
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-519-m363}
  departure: 979.308
- name: uav971
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-676}
  departure: 981.42
- name: uav972
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-564}
  departure: 981.956
- name: uav973
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-238-m301}
  departure: 982.135
- name: uav974
  start: [342.5899859864244, 1743.5241419691267]
  route: {origin: vp-549, destination: vp-200-m54}
  departure: 982.98
- name: uav975
  start: [1180.7844929467851, 421.01721454224554]
  route: {origin: vp-238-m301, destination: vp-591-m313}
  departure: 983.871
- name: uav976
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-531}
  departure: 984.769
- name: uav977
  start: [1067.3957949676164, 1523.6875012066143]
  route: {origin: vp-447, destination: vp-365-m178}
  departure: 987.821
- name: uav978
  start: [788.7368653897483, 1235.942002906006]
  route: {origin: vp-546, destination: vp-280-m86}
  departure: 988.43
- name: uav979
  start: [536.9680455817848, 758.6052982781779]
  route: {origin: vp-443-m276, destination: vp-153-m96}
  departure: 988.799
- name: uav980
  start: [781.1818984579065, 540.4006643473994]
  route: {origin: vp-236-m135, destination: vp-546}
  departure: 989.773
- name: uav981
  start: [293.89560970529953, 1038.094398014613]
  route: {origin: vp-207, destination: vp-737}
  departure: 989.912
- name: uav982
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-307}
  departure: 991.455
- name: uav983
  start: [417.43935898632844, 1147.343975352756]
  route: {origin: vp-201-m49, destination: vp-312}
  departure: 991.681
- name: uav984
  start: [327.0390786223536, 1007.8211331976178]
  route: {origin: vp-206, destination: vp-117}
  departure: 991.878
- name: uav985
  start: [904.9277233316876, 1843.1636327709348]
  route: {origin: vp-293-m94, destination: vp-737}
  departure: 995.7
- name: uav986
  start: [1830.369320205004, 86.48496784347998]
  route: {origin: vp-428-m203, destination: vp-531}
  departure: 997.363
- name: uav987
  start: [1254.709088736365, 433.8468312772514]
  route: {origin: vp-614, destination: vp-328}
  departure: 997.718
- name: uav988
  start: [1218.2828759425706, 1127.4123832148562]
  route: {origin: vp-493, destination: vp-756}
  departure: 997.996
- name: uav989
  start: [1487.4362686948934, 1377.1213968164834]
  route: {origin: vp-663-m409, destination: vp-196-m44}
  departure: 998.002
- name: uav990
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-44-m7}
  departure: 998.6
- name: uav991
  start: [564.1861021844777, 915.4374687972218]
  route: {origin: vp-543-m272, destination: vp-160-m23}
  departure: 999.746
- name: uav992
  start: [1045.665963629078, 752.0346411288787]
  route: {origin: vp-385, destination: vp-423}
  departure: 1000.08
- name: uav993
  start: [997.5495723777464, 873.7964971305695]
  route: {origin: vp-241, destination: vp-394}
  departure: 1002.587
- name: uav994
  start: [195.52270403678642, 309.16220269619544]
  route: {origin: vp-535, destination: vp-634}
  departure: 1003.219
- name: uav995
  start: [1384.6949539034376, 914.8142185987998]
  route: {origin: vp-187-m78, destination: vp-312}
  departure: 1004.386
- name: uav996
  start: [175.74366918761945, 1159.6514030141834]
  route: {origin: vp-97-m15, destination: vp-141}
  departure: 1004.731
- name: uav997
  start: [935.7649891162707, 746.0567556491814]
  route: {origin: vp-383, destination: vp-87-m106}
  departure: 1006.164
- name: uav998
  start: [558.5076831080846, 403.41138948325863]
  route: {origin: vp-756, destination: vp-737}
  departure: 1006.386
- name: uav999
  start: [810.1692780065657, 1503.32424227619]
  route: {origin: vp-141, destination: vp-676}
  departure: 1008.29
- name: uav1000
  start: [1734.8808942436576, 231.47326660729001]
  route: {origin: vp-160-m23, destination: vp-469-m221}
  departure: 1008.393
